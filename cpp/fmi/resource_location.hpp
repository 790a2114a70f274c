// The resources folder an importer passes as a URI (FMI 2.0 fmuResourceLocation,
// "file:///tmp/x/resources") or a path (FMI 3.0 resourcePath), as a local path.
#pragma once

#include <string>

namespace hydrolink::fmi {

// "file:///a%20b/resources/" -> "/a b/resources"; a plain path is returned without its
// trailing slash. Throws std::invalid_argument for another scheme.
std::string resource_path(const std::string& location);

}  // namespace hydrolink::fmi
