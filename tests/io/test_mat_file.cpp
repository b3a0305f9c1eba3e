#include <gtest/gtest.h>

#include "amr_test_util.hpp"
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <fstream>

#include "amr/core/error.hpp"
#include "amr/io/arc_length_timing.hpp"
#include "amr/io/mat_file.hpp"

using namespace amr;
namespace fs = std::filesystem;

namespace {
const fs::path kGps = amr::test::sharedDatasets() / "victoria-park/aa3_gpsx.mat";
const fs::path kDr = amr::test::sharedDatasets() / "victoria-park/aa3_dr.mat";

fs::path tmpFile(const std::string& name) { return amr::test::scratchDir("mat") / name; }

/// Bytes of a Level 5 MAT-file written here by hand, little- or big-endian, from the format description.
struct MatBuilder {
  bool big = false;
  std::vector<uint8_t> out;
  void put(std::vector<uint8_t>& b, uint64_t v, size_t n) const {
    for (size_t i = 0; i < n; ++i) b.push_back(uint8_t(v >> (8 * (big ? n - 1 - i : i))));
  }
  void pad(std::vector<uint8_t>& b) const {
    while (b.size() % 8) b.push_back(0);
  }
  std::vector<uint8_t> tagged(uint32_t type, const std::vector<uint8_t>& data, bool small = false) const {
    std::vector<uint8_t> b;
    if (small) {  // small data element: count << 16 | type, data in the second word
      put(b, (uint64_t(data.size()) << 16) | type, 4);
      b.insert(b.end(), data.begin(), data.end());
      while (b.size() < 8) b.push_back(0);
      return b;
    }
    put(b, type, 4);
    put(b, data.size(), 4);
    b.insert(b.end(), data.begin(), data.end());
    pad(b);
    return b;
  }
  /// miMATRIX of class `cls` whose real part is `values` stored as data type `type` (size `ts`).
  std::vector<uint8_t> matrix(const std::string& name, uint32_t cls, int rows, int cols, uint32_t type, size_t ts,
                              const std::vector<double>& values, uint32_t extraFlags = 0) const {
    std::vector<uint8_t> flags, dims, nm(name.begin(), name.end()), re;
    put(flags, cls | extraFlags, 4);
    put(flags, 0, 4);
    put(dims, uint32_t(rows), 4);
    put(dims, uint32_t(cols), 4);
    for (double v : values) {
      uint64_t u;
      if (type == 9) {
        std::memcpy(&u, &v, 8);
      } else {
        u = uint64_t(int64_t(v));
      }
      put(re, u, ts);
    }
    std::vector<uint8_t> body;
    for (const auto& e : {tagged(6, flags), tagged(5, dims), tagged(1, nm, nm.size() <= 4), tagged(type, re)})
      body.insert(body.end(), e.begin(), e.end());
    return tagged(14, body);
  }
  void header() {
    std::string text = "MATLAB 5.0 MAT-file, written by test_mat_file";
    text.resize(116, ' ');
    out.assign(text.begin(), text.end());
    out.resize(124, 0);
    put(out, 0x0100, 2);
    const char* ind = big ? "MI" : "IM";
    out.push_back(uint8_t(ind[0]));
    out.push_back(uint8_t(ind[1]));
  }
  void add(const std::vector<uint8_t>& e) { out.insert(out.end(), e.begin(), e.end()); }
  void addCompressed(const std::vector<uint8_t>& e) {
    uLongf n = compressBound(uLong(e.size()));
    std::vector<uint8_t> z(n);
    ASSERT_EQ(compress2(z.data(), &n, e.data(), uLong(e.size()), 6), Z_OK);
    z.resize(n);
    put(out, 15, 4);
    put(out, z.size(), 4);
    out.insert(out.end(), z.begin(), z.end());  // not padded
  }
  fs::path save(const std::string& name) const {
    const auto f = tmpFile(name);
    std::ofstream(f, std::ios::binary).write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
    return f;
  }
};

std::string badInputOf(const fs::path& f) {
  try {
    io::readMatFile(f);
  } catch (const BadInput& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MatFile, ReadsNumericMatricesCompressedOrNotInBothByteOrders) {
  for (bool big : {false, true}) {
    MatBuilder b;
    b.big = big;
    b.header();
    b.add(b.matrix("xy", 6, 2, 3, 9, 8, {1.5, -2, 3, 4, 5e300, -0.25}));    // double, 2x3 column-major
    b.add(b.matrix("t", 12, 3, 1, 5, 4, {20967, -1, 2147483647}));          // int32 class, miINT32 data
    b.add(b.matrix("small", 6, 1, 2, 2, 1, {7, 255}));                     // double stored as miUINT8 (MATLAB does)
    b.add(b.matrix("s", 2, 1, 1, 9, 8, {}));                                // a struct: listed, not read
    b.addCompressed(b.matrix("packed", 6, 1, 4, 3, 2, {-3, 0, 300, -32768}));  // miINT16 inside miCOMPRESSED
    b.add(b.matrix("last", 7, 1, 1, 7, 4, {0}));
    const auto f = b.save(big ? "big.mat" : "little.mat");
    const auto m = io::readMatFile(f);
    ASSERT_EQ(m.arrays.size(), 5u) << (big ? "big-endian" : "little-endian");
    const auto& xy = m.get("xy");
    EXPECT_EQ(xy.rows, 2u);
    EXPECT_EQ(xy.cols, 3u);
    EXPECT_EQ(xy.mxClass, "double");
    EXPECT_EQ(xy.values, (std::vector<double>{1.5, -2, 3, 4, 5e300, -0.25}));
    EXPECT_EQ(m.vector("t"), (std::vector<double>{20967, -1, 2147483647}));
    EXPECT_EQ(m.get("t").mxClass, "int32");
    EXPECT_EQ(m.vector("small"), (std::vector<double>{7, 255}));
    EXPECT_EQ(m.vector("packed"), (std::vector<double>{-3, 0, 300, -32768}));
    EXPECT_EQ(m.vector("last"), (std::vector<double>{0}));
    ASSERT_EQ(m.skipped.size(), 1u);
    EXPECT_EQ(m.skipped[0].first, "s");
    // Errors name the file and the variable.
    try {
      m.get("s");
      FAIL();
    } catch (const BadInput& e) {
      EXPECT_NE(std::string(e.what()).find("'s' is a struct"), std::string::npos) << e.what();
    }
    try {
      m.vector("xy");
      FAIL();
    } catch (const BadInput& e) {
      EXPECT_NE(std::string(e.what()).find("'xy' is 2x3, expected a vector"), std::string::npos) << e.what();
    }
    try {
      m.get("timeGps");
      FAIL();
    } catch (const BadInput& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find(f.string()), std::string::npos) << w;
      EXPECT_NE(w.find("no variable 'timeGps' (the file has: xy, t, small, packed, last)"), std::string::npos) << w;
    }
  }
}

TEST(MatFile, MalformedFilesAreBadInputNamingFileAndPlace) {
  MatBuilder b;
  b.header();
  const auto good = b.matrix("v", 6, 4, 1, 9, 8, {1, 2, 3, 4});
  auto expectBad = [](const fs::path& f, const std::string& part) {
    const std::string w = badInputOf(f);
    EXPECT_NE(w.find(part), std::string::npos) << "got '" << w << "', expected '" << part << "'";
    EXPECT_NE(w.find(f.string()), std::string::npos) << w;
  };
  {  // truncated in the data
    MatBuilder c = b;
    c.add(good);
    c.out.resize(c.out.size() - 9);
    expectBad(c.save("cut.mat"), "only");
  }
  {  // dimensions that do not match the data
    MatBuilder c = b;
    c.add(c.matrix("v", 6, 5, 1, 9, 8, {1, 2, 3, 4}));
    expectBad(c.save("dims.mat"), "variable 'v': 5x1 needs 5 values, the data has 4");
  }
  {  // dimensions of 2^31 - 1 squared: bounded, no allocation
    MatBuilder c = b;
    c.add(c.matrix("huge", 6, 2147483647, 2147483647, 9, 8, {1}));
    expectBad(c.save("huge.mat"), "variable 'huge'");
  }
  {  // a corrupt zlib stream
    MatBuilder c = b;
    c.addCompressed(good);
    c.out[128 + 8 + 4] ^= 0xFF;
    expectBad(c.save("zlib.mat"), "byte 128: compressed element");
  }
  {  // no header
    MatBuilder c;
    c.out.assign(64, 'x');
    expectBad(c.save("short.mat"), "shorter than the 128-byte MAT-file header");
    c.out.assign(200, 'x');
    expectBad(c.save("noheader.mat"), "not a MATLAB 5 MAT-file");
  }
  expectBad(tmpFile("absent.mat"), "no such file");
}

TEST(MatFile, VictoriaParkOriginals) {
  if (!fs::exists(kGps) || !fs::exists(kDr)) GTEST_SKIP() << "Victoria Park .mat files not found at " << kGps.parent_path();
  const auto g = io::readMatFile(kGps);
  const auto& t = g.vector("timeGps");
  ASSERT_EQ(t.size(), 4466u);  // SOURCE.md: 4466 fixes; scipy.io.loadmat reads the same values
  EXPECT_EQ(g.get("timeGps").mxClass, "double");  // class double, stored as miINT32 (scipy shows int32)
  EXPECT_EQ(t.front(), 20967);
  EXPECT_EQ(t.back(), 1570193);
  EXPECT_NEAR(g.vector("La_m").front(), -41.71421779, 1e-8);
  EXPECT_NEAR(g.vector("Lo_m").front(), -67.64927094, 1e-8);
  EXPECT_NEAR(g.vector("Lo_m").back(), -86.07808991, 1e-8);
  const auto d = io::readMatFile(kDr);
  ASSERT_EQ(d.vector("time").size(), 61945u);
  EXPECT_EQ(d.vector("time").back(), 1570540);
  EXPECT_NEAR(d.vector("steering").front(), -0.00347172, 1e-8);
  EXPECT_EQ(d.vector("speed").size(), 61945u);
}

TEST(ArcLengthTiming, DrivesStopsAndDrivesOn) {
  // Timed odometry: 1 m/s for 3 s, standing 3 s, 1 m/s for 2 s (samples every 0.1 s).
  std::vector<double> t, S;
  for (int i = 0; i <= 80; ++i) {
    t.push_back(0.1 * i);
    S.push_back(t.back() < 3 ? t.back() : t.back() < 6 ? 3.0 : t.back() - 3.0);
  }
  // Untimed path: every 0.5 m, three still steps at 3 m.
  const std::vector<double> s = {0, 0.5, 1, 1.5, 2, 2.5, 3, 3, 3, 3, 3.5, 4, 4.5, 5};
  const auto tk = io::timesByArcLength(s, t, S);
  const std::vector<double> expect = {0, 0.5, 1, 1.5, 2, 2.5, 3, 3.875, 4.75, 5.625, 6.5, 7, 7.5, 8};
  ASSERT_EQ(tk.size(), expect.size());
  for (size_t k = 0; k < tk.size(); ++k) EXPECT_NEAR(tk[k], expect[k], 1e-9) << "pose " << k;
}
