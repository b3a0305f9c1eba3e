// MATLAB Level 5 MAT-file reader ("MAT-File Format", The MathWorks, 2012, ch. 1): a 128-byte header
// (text, subsystem offset, version, endian indicator "IM"/"MI"), then data elements, each an 8-byte tag
// (type, byte count; or the "small element" form with both in the first word and <= 4 data bytes) and its
// data padded to 8 bytes. miMATRIX holds array flags, dimensions, name and the real part; miCOMPRESSED holds
// one zlib-compressed element. Every count is checked against the bytes left before it is used.
#include "amr/io/mat_file.hpp"

#include <zlib.h>

#include <cstring>
#include <fstream>

#include "amr/core/error.hpp"

namespace amr::io {
namespace {

enum MiType : uint32_t {
  miINT8 = 1, miUINT8 = 2, miINT16 = 3, miUINT16 = 4, miINT32 = 5, miUINT32 = 6, miSINGLE = 7, miDOUBLE = 9,
  miINT64 = 12, miUINT64 = 13, miMATRIX = 14, miCOMPRESSED = 15, miUTF8 = 16, miUTF16 = 17, miUTF32 = 18
};

const char* className(uint32_t c) {
  static const char* names[] = {"unknown", "cell",  "struct", "object", "char",  "sparse", "double", "single",
                                "int8",    "uint8", "int16",  "uint16", "int32", "uint32", "int64",  "uint64"};
  return c < 16 ? names[c] : "unknown";
}

size_t typeSize(uint32_t t) {
  switch (t) {
    case miINT8: case miUINT8: case miUTF8: return 1;
    case miINT16: case miUINT16: case miUTF16: return 2;
    case miINT32: case miUINT32: case miSINGLE: case miUTF32: return 4;
    case miDOUBLE: case miINT64: case miUINT64: return 8;
    default: return 0;
  }
}

class Parser {
 public:
  Parser(std::string file, bool little, const MatReadOptions& opt) : file_(std::move(file)), little_(little), opt_(opt) {}

  uint64_t uint(const uint8_t* p, size_t n) const {
    uint64_t v = 0;
    for (size_t i = 0; i < n; ++i) v |= uint64_t(p[little_ ? i : n - 1 - i]) << (8 * i);
    return v;
  }
  uint32_t u32(const uint8_t* p) const { return uint32_t(uint(p, 4)); }

  double value(const uint8_t* p, uint32_t type) const {
    const uint64_t u = uint(p, typeSize(type));
    switch (type) {
      case miINT8: return double(int8_t(u));
      case miUINT8: return double(uint8_t(u));
      case miINT16: return double(int16_t(u));
      case miUINT16: return double(uint16_t(u));
      case miINT32: return double(int32_t(u));
      case miUINT32: return double(uint32_t(u));
      case miINT64: return double(int64_t(u));
      case miUINT64: return double(u);
      case miSINGLE: {
        const uint32_t w = uint32_t(u);
        float f;
        std::memcpy(&f, &w, 4);
        return double(f);
      }
      default: {
        double d;
        std::memcpy(&d, &u, 8);
        return d;
      }
    }
  }

  [[noreturn]] void fail(uint64_t offset, const std::string& what) const {
    throwBadInput(file_, where_ + "byte " + std::to_string(offset) + ": " + what);
  }

  struct Element {
    uint32_t type = 0;
    const uint8_t* data = nullptr;
    size_t bytes = 0;
    size_t next = 0;  ///< offset of the element after this one (padding included, clamped to the end)
  };

  /// The element at `pos` of buf[0, n); `base` is buf's offset in the file (for messages).
  Element element(const uint8_t* buf, size_t n, size_t pos, uint64_t base) const {
    if (n - pos < 8) fail(base + pos, "truncated data element tag (" + std::to_string(n - pos) + " bytes left)");
    Element e;
    const uint32_t w = u32(buf + pos);
    if (w >> 16) {  // small data element: byte count in the upper half, data in the tag's second word
      e.type = w & 0xFFFF;
      e.bytes = w >> 16;
      if (e.bytes > 4) fail(base + pos, "small data element of " + std::to_string(e.bytes) + " bytes (at most 4)");
      e.data = buf + pos + 4;
      e.next = pos + 8;
      return e;
    }
    e.type = w;
    const uint64_t bytes = u32(buf + pos + 4);
    if (bytes > n - pos - 8)
      fail(base + pos, "data element of " + std::to_string(bytes) + " bytes, only " + std::to_string(n - pos - 8) +
                           " left");
    e.bytes = size_t(bytes);
    e.data = buf + pos + 8;
    const size_t padded = e.type == miCOMPRESSED ? e.bytes : (e.bytes + 7) / 8 * 8;  // compressed: not padded
    e.next = pos + 8 + std::min(padded, n - pos - 8);
    return e;
  }

  std::vector<uint8_t> inflateElement(const Element& e, uint64_t offset) const {
    std::vector<uint8_t> out(std::min<uint64_t>(opt_.maxElementBytes, std::max<size_t>(4096, 4 * e.bytes)));
    z_stream z{};
    if (inflateInit(&z) != Z_OK) fail(offset, "zlib initialisation failed");
    z.next_in = const_cast<Bytef*>(e.data);
    z.avail_in = uInt(e.bytes);
    size_t done = 0;
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
      if (done == out.size()) {
        if (out.size() >= opt_.maxElementBytes) {
          inflateEnd(&z);
          fail(offset, "compressed element inflates beyond " + std::to_string(opt_.maxElementBytes) + " bytes");
        }
        out.resize(size_t(std::min<uint64_t>(opt_.maxElementBytes, 2 * uint64_t(out.size()))));
      }
      z.next_out = out.data() + done;
      z.avail_out = uInt(std::min<size_t>(out.size() - done, 1u << 30));
      rc = inflate(&z, Z_NO_FLUSH);
      done = size_t(z.next_out - out.data());
      if (rc == Z_STREAM_END) break;
      if (rc != Z_OK && !(rc == Z_BUF_ERROR && z.avail_out == 0)) {
        const std::string msg = rc == Z_BUF_ERROR ? "truncated zlib stream" : (z.msg ? z.msg : "zlib error");
        inflateEnd(&z);
        fail(offset, "compressed element: " + msg);
      }
    }
    inflateEnd(&z);
    out.resize(done);
    return out;
  }

  void matrix(const Element& m, uint64_t offset, MatFile& mf) const {
    const uint8_t* buf = m.data;
    const size_t n = m.bytes;
    const Element flags = element(buf, n, 0, offset + 8);
    if (flags.type != miUINT32 || flags.bytes != 8) fail(offset, "miMATRIX without its array flags");
    const uint32_t f = u32(flags.data), cls = f & 0xFF;
    const Element dims = element(buf, n, flags.next, offset + 8);
    if (dims.type != miINT32 || dims.bytes < 8 || dims.bytes % 4) fail(offset, "miMATRIX without its dimensions");
    const Element name = element(buf, n, dims.next, offset + 8);
    if (name.type != miINT8) fail(offset, "miMATRIX without its name");
    MatArray a;
    a.name.assign(reinterpret_cast<const char*>(name.data), name.bytes);
    if (a.name.empty()) a.name = "(unnamed)";
    a.mxClass = className(cls);
    const std::string var = "variable '" + a.name + "'";
    uint64_t cols = 1;
    for (size_t k = 0; k < dims.bytes / 4; ++k) {
      const int32_t d = int32_t(u32(dims.data + 4 * k));
      if (d < 0) fail(offset, var + ": negative dimension " + std::to_string(d));
      if (k == 0) a.rows = size_t(d);
      else cols *= uint64_t(d);
      if (cols > opt_.maxElementBytes) fail(offset, var + ": more than " + std::to_string(opt_.maxElementBytes) + " columns");
    }
    a.cols = size_t(cols);
    const uint64_t count = uint64_t(a.rows) * cols;  // < 2^31 * 2^30
    if (cls < 6 || cls > 15) return mf.skipped.push_back({a.name, a.mxClass});
    if (f & 0x0800) return mf.skipped.push_back({a.name, "complex " + a.mxClass});
    if (f & 0x0200) return mf.skipped.push_back({a.name, "logical"});
    const Element re = element(buf, n, name.next, offset + 8);
    const size_t ts = typeSize(re.type);
    if (ts == 0 || re.type >= miUTF8) fail(offset, var + ": real part of data type " + std::to_string(re.type) + " is not numeric");
    if (re.bytes % ts) fail(offset, var + ": " + std::to_string(re.bytes) + " data bytes, not a multiple of " + std::to_string(ts));
    if (re.bytes / ts != count)
      fail(offset, var + ": " + std::to_string(a.rows) + "x" + std::to_string(a.cols) + " needs " + std::to_string(count) +
                       " values, the data has " + std::to_string(re.bytes / ts));
    a.values.resize(size_t(count));
    for (size_t i = 0; i < a.values.size(); ++i) a.values[i] = value(re.data + i * ts, re.type);
    mf.arrays.push_back(std::move(a));
  }

  /// Top-level (or decompressed) elements of buf[0, n).
  void elements(const uint8_t* buf, size_t n, uint64_t base, bool inCompressed, MatFile& mf) const {
    size_t pos = 0;
    while (pos < n) {
      if (inCompressed && n - pos < 8) break;  // zlib output of one element: trailing bytes are padding
      const Element e = element(buf, n, pos, base);
      if (e.type == miCOMPRESSED) {
        if (inCompressed) fail(base + pos, "compressed element inside a compressed element");
        const auto inner = inflateElement(e, base + pos);
        where_ = "compressed element at byte " + std::to_string(base + pos) + ", inflated ";
        elements(inner.data(), inner.size(), 0, true, mf);
        where_.clear();
      } else if (e.type == miMATRIX) {
        matrix(e, base + pos, mf);
      }  // other top-level elements (subsystem data, ...) are skipped
      pos = e.next;
    }
  }

 private:
  std::string file_;
  bool little_;
  MatReadOptions opt_;
  mutable std::string where_;  ///< message prefix inside a compressed element
};

}  // namespace

const MatArray& MatFile::get(const std::string& name) const {
  for (const auto& a : arrays)
    if (a.name == name) return a;
  for (const auto& [n, why] : skipped)
    if (n == name) throwBadInput(file, "variable '" + name + "' is a " + why + " array (only numeric real matrices are read)");
  std::string have;
  for (const auto& a : arrays) have += (have.empty() ? "" : ", ") + a.name;
  throwBadInput(file, "no variable '" + name + "' (the file has: " + (have.empty() ? "none" : have) + ")");
}

const std::vector<double>& MatFile::vector(const std::string& name) const {
  const MatArray& a = get(name);
  if (a.rows != 1 && a.cols != 1)
    throwBadInput(file, "variable '" + name + "' is " + std::to_string(a.rows) + "x" + std::to_string(a.cols) +
                            ", expected a vector");
  return a.values;
}

MatFile readMatFile(const std::filesystem::path& path, const MatReadOptions& opt) {
  MatFile mf;
  mf.file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throwBadInput(mf.file, "no such file");
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) throwBadInput(mf.file, "cannot read its size");
  if (size > opt.maxFileBytes) throwBadInput(mf.file, "larger than " + std::to_string(opt.maxFileBytes) + " bytes");
  std::vector<uint8_t> bytes(size_t(size), 0);
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size))) throwBadInput(mf.file, "cannot read");
  if (size >= 10 && std::memcmp(bytes.data(), "MATLAB 7.3", 10) == 0)
    throwBadInput(mf.file, "a MATLAB 7.3 (HDF5) MAT-file: not read; save it with -v7 or -v6");
  if (size < 128) throwBadInput(mf.file, "shorter than the 128-byte MAT-file header");
  bool little;
  if (bytes[126] == 'I' && bytes[127] == 'M') {
    little = true;
  } else if (bytes[126] == 'M' && bytes[127] == 'I') {
    little = false;
  } else {
    throwBadInput(mf.file, "not a MATLAB 5 MAT-file (no IM/MI endian indicator at byte 126; v4 files are not read)");
  }
  Parser p(mf.file, little, opt);
  p.elements(bytes.data() + 128, bytes.size() - 128, 128, false, mf);
  return mf;
}

}  // namespace amr::io
