// Seeded random inputs through decode-and-check (the LCM thread's whole path, without LCM):
// random bytes, valid lists with random byte flips, truncations and splices. Nothing may crash
// or throw; whatever passes must be finite and within the caps. GNEP_LCM_FUZZ_INPUTS overrides
// the count (default 1,000,000).
#include "input_gate.hpp"
#include "lcm_test_support.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>

using namespace gnep;
using namespace gnep::lcmd;
using namespace gnep::lcmd::test;
using S = gnep_lcm::planner_status_t;

TEST_CASE("a million seeded random inputs: no crash, only checked lists pass", "[lcm][fuzz]") {
  const char* env = std::getenv("GNEP_LCM_FUZZ_INPUTS");
  const long inputs = env != nullptr ? std::atol(env) : 1'000'000L;
  std::mt19937_64 rng(20261213);
  const std::int64_t now = wall_utime();

  // Seeds: valid lists with 0, 1, 3 and 10 objects.
  std::vector<std::vector<std::uint8_t>> seeds;
  for (int n : {0, 1, 3, 10}) {
    auto m = paper_list(1, now);
    for (int i = 1; i < n; ++i) m.objects.push_back(make_car(10 + i, 5.0 * i, -30.0, 0.0, 3.0));
    m.objects.resize(static_cast<std::size_t>(n));
    m.num_objects = n;
    seeds.push_back(encode(m));
  }
  InboundCaps caps;
  caps.max_objects = 8;  // so that the seed with 10 objects exercises the capacity check
  DecodeWorkspace ws{caps};
  InputGate gate{GateOptions{}};
  InputSnapshot s;
  std::map<int, long> codes;
  std::vector<std::uint8_t> buf;
  buf.reserve(1 << 17);
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < inputs; ++k) {
    const auto& seed = seeds[rng() % seeds.size()];
    const unsigned mode = static_cast<unsigned>(rng() % 8);
    buf.assign(seed.begin(), seed.end());
    if (mode == 0) {  // pure random bytes, random length up to 2 kB (or a huge one now and then)
      const std::size_t n = (rng() % 1000 == 0) ? 70000 : rng() % 2048;
      buf.resize(n);
      for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
    } else if (mode == 1) {  // random bytes after a valid fingerprint
      buf.resize(8 + rng() % 2048);
      for (std::size_t i = 8; i < buf.size(); ++i) buf[i] = static_cast<std::uint8_t>(rng());
    } else if (mode <= 4) {  // flip 1..8 random bytes of a valid list
      const int flips = 1 + static_cast<int>(rng() % 8);
      for (int f = 0; f < flips; ++f) buf[rng() % buf.size()] = static_cast<std::uint8_t>(rng());
    } else if (mode == 5) {  // truncate
      buf.resize(rng() % buf.size());
    } else if (mode == 6) {  // overwrite a count or length field with an extreme value
      static const std::uint32_t extremes[] = {0u, 1u, 0x7fffffffu, 0x80000000u, 0xffffffffu, 65u, 9u, 100000u};
      const std::size_t at = (rng() % 2 == 0) ? 24 : 24 + 4 + 4 + 1 + static_cast<std::size_t>(object_wire_size());
      const std::uint32_t v = extremes[rng() % 8];
      for (int i = 0; i < 4; ++i) buf[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
    } else {  // a random double field set to NaN / inf / huge
      const std::size_t at = 8 + rng() % (buf.size() - 8 - 8 + 1);
      const double vals[] = {std::nan(""), INFINITY, -INFINITY, 1e300, -0.0};
      std::uint64_t bits;
      const double v = vals[rng() % 5];
      std::memcpy(&bits, &v, 8);
      for (int i = 0; i < 8 && at + static_cast<std::size_t>(i) < buf.size(); ++i)
        buf[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
    }
    decode_and_check(buf.data(), static_cast<int>(buf.size()), ws, s);
    if (s.code == S::OK) {
      gate.check(s, s.utime);  // order checks on whatever survived
      REQUIRE(s.has_ego);
      REQUIRE(std::isfinite(s.ego.x + s.ego.y + s.ego.yaw + s.ego.v + s.ego.a));
      REQUIRE(s.num_objects <= caps.max_objects);
      for (int i = 0; i < s.num_objects; ++i) {
        const TrackedObject& o = s.objects[static_cast<std::size_t>(i)];
        REQUIRE(std::isfinite(o.x + o.y + o.yaw + o.v + o.a + o.length + o.width));
        REQUIRE(o.length > 0.0);
      }
    }
    codes[s.code]++;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("fuzz: %ld inputs in %.2f s (%.2f us each); codes:", inputs, secs, 1e6 * secs / static_cast<double>(inputs));
  for (const auto& [code, n] : codes) std::printf(" %d:%ld", code, n);
  std::printf("\n");
  CHECK(codes.size() >= 8);  // the inputs reached many different checks
  CHECK(codes[S::OK] > 0);   // and some survived them all
  CHECK(ws.message().objects.capacity() == static_cast<std::size_t>(kMaxObjectsHard));  // never grew
}
