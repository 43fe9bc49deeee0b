#include "hndp/deploy/bus_spec.h"

#include <net/if.h>

namespace hndp::deploy {

namespace {

const char kForms[] = "expected 'sim', 'socketcan:<interface>' or an interface name (e.g. can0)";

bool ValidInterface(const std::string& name, std::string* error) {
  if (name.empty()) {
    *error = std::string("empty interface name; ") + kForms;
    return false;
  }
  if (name.size() >= IFNAMSIZ) {
    *error = "interface name '" + name + "' is longer than " + std::to_string(IFNAMSIZ - 1) +
             " characters";
    return false;
  }
  for (char c : name)
    if (c == '/' || c == ' ' || c == '\t' || c == ':') {
      *error = "interface name '" + name + "' contains '" + std::string(1, c) + "'";
      return false;
    }
  return true;
}

}  // namespace

bool ParseBusSpec(const std::string& text, BusSpec* out, std::string* error) {
  *out = BusSpec();
  if (text == "sim") {
    out->interface = "sim";
    return true;
  }
  const size_t colon = text.find(':');
  if (colon == std::string::npos) {
    out->kind = BusSpec::Kind::kSocketCan;
    out->interface = text;
    return ValidInterface(text, error);
  }
  const std::string scheme = text.substr(0, colon);
  if (scheme != "socketcan") {
    *error = "unknown bus scheme '" + scheme + "'; " + kForms;
    return false;
  }
  out->kind = BusSpec::Kind::kSocketCan;
  out->interface = text.substr(colon + 1);
  return ValidInterface(out->interface, error);
}

}  // namespace hndp::deploy
