// The model-reader harnesses (OBJ, glTF, GLB, PLY, OFF): the bytes as a file
// of that extension through read_model, with every element mode's work
// (welding, components) and the up-axis guess.
#pragma once

#include "fuzz.h"
#include "mesh/read.h"

namespace gf::fuzz {

inline int read_model_file(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const std::string path = write_file("model" + extension, text(data, size));
  return run([&] { mesh::read_model(path, mesh::ElementMode::components, mesh::UpChoice::automatic); });
}

}  // namespace gf::fuzz
