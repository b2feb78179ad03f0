// Lanterne's version: `git describe --always --dirty` of the checkout it was built
// from ("94a0d85", "94a0d85-dirty", a tag), or "unknown" when built from a folder that
// is no git checkout. The definition is generated at build time (cmake/version.cmake).
#pragma once

namespace lanterne::app {

const char* version();

} // namespace lanterne::app
