#include "resource_location.hpp"

#include <cstdlib>
#include <stdexcept>

namespace hydrolink::fmi {

std::string resource_path(const std::string& location) {
  std::string p = location;
  if (p.rfind("file:", 0) == 0) {
    p = p.substr(5);
    if (p.rfind("///", 0) == 0) p = p.substr(2);                  // file:///path
    else if (p.rfind("//localhost/", 0) == 0) p = p.substr(11);   // file://localhost/path
    std::string out;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p[i] == '%' && i + 2 < p.size()) {
        out += static_cast<char>(std::strtol(p.substr(i + 1, 2).c_str(), nullptr, 16));
        i += 2;
      } else {
        out += p[i];
      }
    }
    p = out;
  } else if (p.find("://") != std::string::npos) {
    throw std::invalid_argument("resource location '" + location + "': expected a file: URI or a path");
  }
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}

}  // namespace hydrolink::fmi
