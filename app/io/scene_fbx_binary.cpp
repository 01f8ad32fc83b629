// The binary FBX parser: node records (32-bit offsets before version 7500, 64-bit from it), typed
// properties, arrays raw or zlib-compressed.
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "app/io/scene_detail.h"
#include "cagelab/io/text_parse.h"

namespace cagelab::app::scene_detail {
namespace {

class FbxBinaryReader {
 public:
  FbxBinaryReader(std::string_view data, const std::string& name) : d_(data), name_(name) {}

  Status read(FbxNode& root) {
    const uint32_t version = u32(23);
    wide_ = version >= 7500;
    size_t pos = 27;
    for (;;) {
      bool end = false;
      Status s = read_record(pos, root, 0, end);
      if (!s) return s;
      if (end) break;
    }
    return Status::success();
  }

 private:
  Status error(size_t at, const std::string& what) const {
    return Status::error(name_ + ": byte " + std::to_string(at) + ": " + what);
  }
  uint64_t le(size_t at, int n) const {
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(d_[at + static_cast<size_t>(i)]);
    return v;
  }
  uint32_t u32(size_t at) const { return static_cast<uint32_t>(le(at, 4)); }

  // One node record at `pos` (advanced past it). A null record, or the end of the data at the top
  // level (files without the final null record), sets `end`.
  Status read_record(size_t& pos, FbxNode& parent, int depth, bool& end) {
    if (depth > kMaxFbxDepth) return error(pos, "nodes nested too deeply");
    const size_t header = wide_ ? 25 : 13;
    if (pos + header > d_.size()) {
      if (depth == 0) {
        end = true;
        return Status::success();
      }
      return error(pos, "truncated node record");
    }
    const int w = wide_ ? 8 : 4;
    const uint64_t end_offset = le(pos, w);
    const uint64_t num_props = le(pos + static_cast<size_t>(w), w);
    const uint64_t props_len = le(pos + 2 * static_cast<size_t>(w), w);
    const size_t name_len = static_cast<unsigned char>(d_[pos + 3 * static_cast<size_t>(w)]);
    if (end_offset == 0) {
      pos += header;
      end = true;
      return Status::success();
    }
    const size_t start = pos;
    if (end_offset > d_.size() || end_offset < start + header + name_len)
      return error(start, "node end offset " + std::to_string(end_offset) + " out of range (" +
                              std::to_string(d_.size()) + " bytes)");
    pos += header;
    parent.children.emplace_back();
    FbxNode& node = parent.children.back();
    node.name.assign(d_.data() + pos, name_len);
    pos += name_len;
    const size_t props_end = pos + props_len;
    if (props_len > end_offset - pos) return error(start, "property list runs past the node");
    const bool keep = keeps_numbers(node.name);
    for (uint64_t i = 0; i < num_props; ++i) {
      Status s = read_property(pos, props_end, keep, node);
      if (!s) return s;
    }
    pos = props_end;
    while (pos < end_offset) {
      bool child_end = false;
      Status s = read_record(pos, node, depth + 1, child_end);
      if (!s) return s;
      if (child_end) break;
      if (pos > end_offset) return error(start, "child node runs past its parent");
    }
    pos = static_cast<size_t>(end_offset);
    return Status::success();
  }

  Status read_property(size_t& pos, size_t end, bool keep, FbxNode& node) {
    if (pos >= end) return error(pos, "property list shorter than its count");
    const char type = d_[pos++];
    auto need = [&](size_t n) { return n <= end - pos; };
    size_t scalar = 0;
    switch (type) {
      case 'C':
        scalar = 1;
        break;
      case 'Y':
        scalar = 2;
        break;
      case 'I':
      case 'F':
        scalar = 4;
        break;
      case 'D':
      case 'L':
        scalar = 8;
        break;
      default:
        break;
    }
    if (scalar) {
      if (!need(scalar)) return error(pos, "truncated property");
      pos += scalar;
      return Status::success();
    }
    if (type == 'S' || type == 'R') {
      if (!need(4)) return error(pos, "truncated property");
      const size_t len = u32(pos);
      pos += 4;
      if (!need(len)) return error(pos, "string or raw property runs past its node");
      pos += len;
      return Status::success();
    }
    if (type == 'f' || type == 'd' || type == 'l' || type == 'i' || type == 'b') {
      if (!need(12)) return error(pos, "truncated array header");
      const uint64_t count = u32(pos), encoding = u32(pos + 4), stored = u32(pos + 8);
      pos += 12;
      if (!need(stored)) return error(pos, "array data runs past its node");
      const size_t elem = type == 'd' || type == 'l' ? 8 : type == 'b' ? 1 : 4;
      const std::string_view raw = d_.substr(pos, stored);
      pos += stored;
      if (!keep || type == 'b') return Status::success();
      const uint64_t bytes = count * elem;
      if (bytes > (uint64_t(1) << 31))
        return error(pos, "array of " + std::to_string(count) + " elements is too large");
      std::string inflated;
      std::string_view body = raw;
      if (encoding == 1) {
        inflated.resize(static_cast<size_t>(bytes));
        uLongf out_len = static_cast<uLongf>(bytes);
        const int z = uncompress(reinterpret_cast<Bytef*>(inflated.data()), &out_len,
                                 reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()));
        if (z != Z_OK || out_len != bytes) return error(pos, "cannot inflate a compressed array of " + node.name);
        body = inflated;
      } else if (encoding != 0) {
        return error(pos, "unknown array encoding " + std::to_string(encoding));
      } else if (raw.size() != bytes) {
        return error(pos,
                     "array of " + std::to_string(count) + " elements holds " + std::to_string(raw.size()) + " bytes");
      }
      node.numbers.reserve(node.numbers.size() + static_cast<size_t>(count));
      for (size_t k = 0; k < count; ++k) {
        const uint64_t bits = le_view(body, k * elem, static_cast<int>(elem));
        double v = 0;
        if (type == 'd') {
          std::memcpy(&v, &bits, 8);
        } else if (type == 'f') {
          const uint32_t b32 = static_cast<uint32_t>(bits);
          float f;
          std::memcpy(&f, &b32, 4);
          v = f;
        } else if (type == 'l') {
          v = static_cast<double>(static_cast<int64_t>(bits));
        } else {
          v = static_cast<double>(static_cast<int32_t>(static_cast<uint32_t>(bits)));
        }
        node.numbers.push_back(v);
      }
      return Status::success();
    }
    return error(pos - 1, "unknown property type " + io_detail::quote_token(std::string_view(&type, 1)));
  }

  static uint64_t le_view(std::string_view b, size_t at, int n) {
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<size_t>(i)]);
    return v;
  }

  std::string_view d_;
  const std::string& name_;
  bool wide_ = false;
};

}  // namespace

bool is_fbx_binary(std::string_view data) {
  static const char magic[] = "Kaydara FBX Binary  ";
  return data.size() >= 27 && data.compare(0, sizeof magic - 1, magic) == 0;
}

Status read_fbx_binary(std::string_view data, const std::string& name, FbxNode& root) {
  if (!is_fbx_binary(data)) return Status::error(name + ": not a binary FBX file");
  return FbxBinaryReader(data, name).read(root);
}

}  // namespace cagelab::app::scene_detail
