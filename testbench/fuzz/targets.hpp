// The readers' fuzz targets, one function a reader, shared by the libFuzzer executables (the fuzz
// preset) and the regression test that replays what they found (testbench/reliability). A reader
// may refuse an input only with its own one-line error; any other exception, a crash, a leak or
// undefined behaviour (under the sanitizers) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace we::fuzz {

void config_input(const std::uint8_t* data, std::size_t size);      // an architecture config (YAML)
void scene_file_input(const std::uint8_t* data, std::size_t size);  // a scene file (YAML), its paths sampled
void exr_input(const std::uint8_t* data, std::size_t size);         // an EXR depth image, opened and read
void mesh_input(const std::uint8_t* data, std::size_t size);  // a PLY ("ply"), GLB ("glTF"), glTF ("{") or OBJ mesh

// The target by name ("config", "scene_file", "exr", "mesh"), or nullptr.
using Target = void (*)(const std::uint8_t*, std::size_t);
Target find(std::string_view name);

}  // namespace we::fuzz
