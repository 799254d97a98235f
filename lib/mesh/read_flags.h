// The flags of the tools that read models (gestalt-group, abstract,
// lod-chain), bound to one mesh::ReadOptions, declared here once.
#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "mesh/model.h"
#include "mesh/read.h"

namespace gf::mesh {

// The element limit of the grouping tools: their time grows faster than the
// count (50,000 elements take about a minute on one core).
constexpr std::uint64_t tool_max_elements = 50000;

// --allow-external-uris -> options.allow_external_uris.
void add_external_uris_flag(CLI::App& app, ReadOptions& options, const std::string& group);

// --max-elements -> options.max_elements (tool_max_elements unless given),
// which the reader names in its messages.
void add_max_elements_flag(CLI::App& app, ReadOptions& options, const std::string& group, const std::string& help);

// After reading: InputError naming `path` when splitting parts into
// components (PLY/OFF, --elements components) went past the limit.
void check_element_count(const Model& model, const ReadOptions& options, const std::string& path);

}  // namespace gf::mesh
