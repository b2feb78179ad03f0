// The player's screenshots (F12, --screenshots): the window's back buffer as a
// PNG named by the time it was taken, in the working directory.
#pragma once

namespace lanterne::app {

void save_screenshot(int width, int height);

} // namespace lanterne::app
