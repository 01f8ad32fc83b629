// The ASCII FBX parser: nodes `Name: value, value, ... { children }`, `;` comments, strings in quotes.
#include <string>
#include <string_view>

#include "app/io/scene_detail.h"
#include "cagelab/io/text_parse.h"

namespace cagelab::app::scene_detail {
namespace {

class FbxAsciiReader {
 public:
  FbxAsciiReader(std::string_view data, const std::string& name) : d_(data), name_(name) {}

  Status read(FbxNode& root) {
    Status s = read_children(root, false, 0);
    if (!s) return s;
    if (pos_ < d_.size()) return error("unexpected '}'");
    return Status::success();
  }

 private:
  enum class Tok { End, Key, Value, Comma, Open, Close };

  Status error(const std::string& what) const { return Status::error_at(name_, line_, what); }

  void skip_space() {
    while (pos_ < d_.size()) {
      const char c = d_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
        ++pos_;
      } else if (c == ';') {
        while (pos_ < d_.size() && d_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  // Reads the next token; for Key and Value, `text` is its text (a string without its quotes).
  Status next(Tok& t, std::string_view& text, bool& quoted) {
    skip_space();
    quoted = false;
    if (pos_ >= d_.size()) {
      t = Tok::End;
      return Status::success();
    }
    const char c = d_[pos_];
    if (c == '{' || c == '}' || c == ',') {
      ++pos_;
      t = c == '{' ? Tok::Open : c == '}' ? Tok::Close : Tok::Comma;
      return Status::success();
    }
    if (c == '"') {
      const size_t end = d_.find('"', pos_ + 1);
      if (end == std::string_view::npos) return error("unterminated string");
      text = d_.substr(pos_ + 1, end - pos_ - 1);
      for (char x : text) line_ += x == '\n';
      pos_ = end + 1;
      quoted = true;
      t = Tok::Value;
      return Status::success();
    }
    const size_t start = pos_;
    while (pos_ < d_.size()) {
      const char x = d_[pos_];
      if (x == ' ' || x == '\t' || x == '\r' || x == '\n' || x == '\v' || x == '\f' || x == '{' || x == '}' ||
          x == ',' || x == '"' || x == ';' || x == ':')
        break;
      ++pos_;
    }
    text = d_.substr(start, pos_ - start);
    if (pos_ < d_.size() && d_[pos_] == ':') {
      ++pos_;
      t = Tok::Key;
      return Status::success();
    }
    if (text.empty()) return error("unexpected character " + io_detail::quote_token(d_.substr(pos_, 1)));
    t = Tok::Value;
    return Status::success();
  }

  // Children until the matching '}' (or the end of the file at depth 0).
  Status read_children(FbxNode& parent, bool keep, int depth) {
    if (depth > kMaxFbxDepth) return error("nodes nested too deeply");
    Tok t;
    std::string_view text;
    bool quoted;
    for (;;) {
      Status s = next(t, text, quoted);
      if (!s) return s;
      if (t == Tok::End) {
        if (depth > 0) return error("missing '}' at the end of the file");
        return Status::success();
      }
      if (t == Tok::Close) {
        if (depth == 0) {
          --pos_;  // reported by read()
          return Status::success();
        }
        return Status::success();
      }
      if (t != Tok::Key) return error("expected a name followed by ':', got " + io_detail::quote_token(text));
      parent.children.emplace_back();
      FbxNode& node = parent.children.back();
      node.name = std::string(text);
      const bool keep_here = keeps_numbers(node.name) || (keep && node.name == "a");
      // Properties: values separated by commas (across lines), then an optional { children }.
      bool expect_value = true;
      for (;;) {
        const size_t save_pos = pos_;
        const long save_line = line_;
        s = next(t, text, quoted);
        if (!s) return s;
        if (t == Tok::Value && expect_value) {
          if (keep_here && !quoted && !text.empty() && text[0] != '*') {
            double v = 0;
            if (io_detail::parse_double(text, v) != io_detail::NumberError::None)
              return error("number expected in " + node.name + ", got " + io_detail::quote_token(text));
            node.numbers.push_back(v);
          }
          expect_value = false;
          continue;
        }
        if (t == Tok::Comma) {  // also a leading one, as in `Content: , "..."`
          expect_value = true;
          continue;
        }
        if (t == Tok::Open) {
          s = read_children(node, keep_here, depth + 1);
          if (!s) return s;
          break;
        }
        // Anything else starts the next node (or closes the parent): give it back.
        pos_ = save_pos;
        line_ = save_line;
        break;
      }
    }
  }

  std::string_view d_;
  const std::string& name_;
  size_t pos_ = 0;
  long line_ = 1;
};

}  // namespace

Status read_fbx_ascii(std::string_view data, const std::string& name, FbxNode& root) {
  return FbxAsciiReader(data, name).read(root);
}

}  // namespace cagelab::app::scene_detail
