// Where the built-in presets (configs/) are found at run time, first match:
// $GF_CONFIG_DIR, <prefix>/share/gestalt-forest/configs next to the
// installed binary, the install prefix given at build time, the source tree
// the binary was built from.
#pragma once

#include <string>

namespace gf {

// Full path of a file in configs/; throws InputError when none is found.
std::string config_file(const std::string& name);

}  // namespace gf
