// A closed cube from -1 to 1 as OBJ text (8 vertices, 12 triangles facing out), for
// tests that write a scene and its mesh to a scratch folder.
#pragma once

namespace lanterne::test {

inline constexpr const char* cube_obj = "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\n"
                                        "v -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
                                        "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 5 7\nf 1 7 3\n"
                                        "f 2 4 8\nf 2 8 6\nf 3 7 8\nf 3 8 4\nf 1 2 6\nf 1 6 5\n";

} // namespace lanterne::test
