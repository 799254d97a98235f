#include "mesh/read_flags.h"

#include "core/error.h"

namespace gf::mesh {

void add_external_uris_flag(CLI::App& app, ReadOptions& options, const std::string& group) {
  app.add_flag("--allow-external-uris", options.allow_external_uris,
               "Follow glTF buffer URIs outside the model's folder (absolute paths, file: URIs, ../); by default "
               "they are refused")
      ->group(group);
}

void add_max_elements_flag(CLI::App& app, ReadOptions& options, const std::string& group, const std::string& help) {
  options.max_elements = tool_max_elements;
  options.max_elements_flag = "--max-elements";
  app.add_option("--max-elements", options.max_elements, help)
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(group);
}

void check_element_count(const Model& model, const ReadOptions& options, const std::string& path) {
  if (model.elements.size() > options.max_elements)
    throw InputError(
        path, "has " + std::to_string(model.elements.size()) + " elements, more than " +
                  (options.max_elements_flag.empty() ? std::string("the limit") : options.max_elements_flag) + " " +
                  std::to_string(options.max_elements) + " (raise it for a big job)");
}

}  // namespace gf::mesh
