// The model-reader harnesses (OBJ, glTF, GLB, PLY, OFF): the bytes as a file
// of that extension through read_model, with every element mode's work
// (welding, components) and the up-axis guess.
#pragma once

#include "fuzz.h"
#include "mesh/read.h"

namespace gf::fuzz {

// The element limit the tools read with (gestalt-group's and lod-chain's
// --max-elements default): a small file may still expand to 10^6 instances
// within ReadOptions' own default, which takes the fuzzer's whole time.
inline int read_model_file(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const std::string path = write_file("model" + extension, text(data, size));
  mesh::ReadOptions options;
  options.max_elements = 50000;
  return run([&] { mesh::read_model(path, options, mesh::ElementMode::components, mesh::UpChoice::automatic); });
}

}  // namespace gf::fuzz
