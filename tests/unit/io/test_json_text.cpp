// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of io/json_text: the bytes are nlohmann's dump() for the same
// values, over random and awkward numbers and strings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "io/json_text.h"

namespace {

using nlohmann::json;

std::string number_text(double v) {
  std::string s;
  gf::io::append_json_number(s, v);
  return s;
}

std::string string_text(const std::string& v) {
  std::string s;
  gf::io::append_json_string(s, v);
  return s;
}

TEST(JsonText, NumbersAreDumpsBytes) {
  const double awkward[] = {0.0,
                            -0.0,
                            1.0,
                            -3.0,
                            0.1,
                            1e-7,
                            123456789012345678.0,
                            1e15,
                            1e16,
                            1e21,
                            5e-324,
                            std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::lowest(),
                            13.406234,
                            52.487123,
                            3.13,
                            27.7};
  for (double v : awkward) EXPECT_EQ(number_text(v), json(v).dump()) << v;
  EXPECT_EQ(number_text(std::nan("")), "null");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), json(std::numeric_limits<double>::infinity()).dump());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-180.0, 180.0);
  for (int i = 0; i < 20000; ++i) {
    // Rounded coordinates as the writers make them, and raw bit patterns.
    const double scale = std::pow(10.0, static_cast<int>(rng() % 9));
    const double rounded = std::round(coordinate(rng) * scale) / scale;
    ASSERT_EQ(number_text(rounded), json(rounded).dump()) << rounded;
    std::uint64_t bits = rng();
    double raw;
    std::memcpy(&raw, &bits, sizeof raw);
    if (std::isfinite(raw)) {
      ASSERT_EQ(number_text(raw), json(raw).dump()) << raw;
    }
  }
  for (std::int64_t v : {std::int64_t{0}, std::int64_t{-1}, std::int64_t{42}, std::numeric_limits<std::int64_t>::min(),
                         std::numeric_limits<std::int64_t>::max()}) {
    std::string s;
    gf::io::append_json_integer(s, v);
    EXPECT_EQ(s, json(v).dump());
  }
}

TEST(JsonText, StringsAreDumpsBytesAndBadUtf8Throws) {
  for (const std::string v : {"", "lot-17", "a \"quoted\" id", "back\\slash", "tab\there", "new\nline", "\x1b[31mred",
                              "Neuk\xc3\xb6lln", "\xe6\x9d\xb1\xe4\xba\xac", "del\x7f"})
    EXPECT_EQ(string_text(v), json(v).dump()) << v;
  EXPECT_THROW(string_text("bad \xff byte"), json::type_error);
}

TEST(JsonText, ObjectsSeparateTheirMembers) {
  std::string out;
  gf::io::JsonObjectText o(out);
  o.key("a");
  gf::io::append_json_integer(out, 1);
  o.key("b");
  gf::io::append_json_string(out, "x");
  o.close();
  EXPECT_EQ(out, json({{"a", 1}, {"b", "x"}}).dump());
  std::string empty;
  gf::io::JsonObjectText(empty).close();
  EXPECT_EQ(empty, "{}");
}

}  // namespace
