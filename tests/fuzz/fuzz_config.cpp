// libFuzzer target for the device-file loader (SAFETY.md: parsers are fuzzed). Any input either
// loads or is refused with a ConfigError naming the source; anything else (another exception,
// a crash, an ASan report, a hang caught by -timeout) is a finding. An accepted input must also
// round-trip: its to_yaml() rendering loads again to the same rendering, and every safety value
// is finite and within its schema range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "apps/support/hesa_config.hpp"
#include "config/loader.hpp"
#include "config/schema_doc.hpp"

namespace {

struct Bound {
  hesa::HesaConfig config;
  hesa::schema::Section root;
  Bound() { hesa::describe(root, config); }
};

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_config: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto* first = new Bound();
  static auto* second = new Bound();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    hesa::config::load_string(text, "fuzz.yaml", first->root);
  } catch (const hesa::config::ConfigError& e) {
    if (e.file() != "fuzz.yaml" || std::string_view(e.what()).substr(0, 9) != "fuzz.yaml") {
      finding("a refusal that does not name the file", e.what());
    }
    return 0;
  }
  const hesa::schema::Section* safety = first->root.find_section("safety");
  for (const auto& f : safety->fields()) {
    if (f.real == nullptr && f.integer == nullptr) continue;  // a text: engineering_override
    const double v = f.real ? *f.real : static_cast<double>(*f.integer);
    if (!std::isfinite(v) || v < f.min || v > f.max) finding("accepted an out-of-range", f.key);
  }
  const std::string rendered = hesa::config::to_yaml(first->root);
  try {
    hesa::config::load_string(rendered, "rendered.yaml", second->root);
  } catch (const hesa::config::ConfigError& e) {
    finding("an accepted file does not round-trip", std::string(e.what()) + "\n" + rendered);
  }
  if (hesa::config::to_yaml(second->root) != rendered) {
    finding("the round trip changed a value", rendered);
  }
  return 0;
}
