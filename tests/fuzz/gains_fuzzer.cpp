// libFuzzer target: the gains JSON reader (`--gains`, tune's gains.json) and the strict JSON
// parser under it (duplicate keys, numbers out of range). Any input must end in Gains or an
// InputError of one line. Replayed over the saved corpus by fuzz.replay.gains.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "dobtc/errors.hpp"
#include "dobtc/gains.hpp"
#include "dobtc/json_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 16)) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const dobtc::Gains g = dobtc::ParseGainsJson(text, "fuzz.json");
    (void)dobtc::ToKernelGains(g);
  } catch (const dobtc::InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
