#include "rpc/mini_json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace cheetah::rpc::json {

const Value* Value::find(const std::string& key) const {
  if (type != Type::Object) return nullptr;
  for (const auto& kv : object)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

namespace {

struct Parser {
  explicit Parser(const std::string& text) : s(text) {}
  const std::string& s;
  size_t i = 0;
  std::string err;
  int depth = 0;

  void ws() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\n' || s[i] == '\t' || s[i] == '\r')) ++i;
  }
  bool fail(const std::string& m) {
    if (err.empty()) err = m + " at byte " + std::to_string(i);
    return false;
  }
  bool literal(const char* word) {
    size_t n = 0;
    while (word[n]) ++n;
    if (s.compare(i, n, word) != 0) return fail("invalid literal");
    i += n;
    return true;
  }
  bool str(std::string* out) {
    if (i >= s.size() || s[i] != '"') return fail("expected '\"'");
    ++i;
    while (i < s.size() && s[i] != '"') {
      char c = s[i++];
      if (c == '\\') {
        if (i >= s.size()) return fail("unterminated escape");
        char e = s[i++];
        switch (e) {
          case '"': case '\\': case '/': out->push_back(e); break;
          case 'n': out->push_back('\n'); break;
          case 't': out->push_back('\t'); break;
          case 'r': out->push_back('\r'); break;
          case 'b': out->push_back('\b'); break;
          case 'f': out->push_back('\f'); break;
          case 'u': {
            if (i + 4 > s.size()) return fail("bad \\u escape");
            const long cp = std::strtol(s.substr(i, 4).c_str(), nullptr, 16);
            i += 4;
            if (cp < 0x80) out->push_back(static_cast<char>(cp));
            else out->push_back('?');  // names only; non-ASCII is not expected
            break;
          }
          default: return fail("bad escape");
        }
      } else {
        out->push_back(c);
      }
    }
    if (i >= s.size()) return fail("unterminated string");
    ++i;
    return true;
  }
  bool value(Value* v) {
    if (++depth > 64) return fail("nesting too deep");
    ws();
    if (i >= s.size()) return fail("unexpected end of input");
    const char c = s[i];
    bool ok = true;
    if (c == '{') {
      v->type = Value::Type::Object;
      ++i;
      ws();
      if (i < s.size() && s[i] == '}') {
        ++i;
      } else {
        while (ok) {
          ws();
          std::string k;
          if (!str(&k)) return false;
          ws();
          if (i >= s.size() || s[i] != ':') return fail("expected ':'");
          ++i;
          v->object.emplace_back(std::move(k), Value{});
          if (!value(&v->object.back().second)) return false;
          ws();
          if (i < s.size() && s[i] == ',') { ++i; continue; }
          if (i < s.size() && s[i] == '}') { ++i; break; }
          return fail("expected ',' or '}'");
        }
      }
    } else if (c == '[') {
      v->type = Value::Type::Array;
      ++i;
      ws();
      if (i < s.size() && s[i] == ']') {
        ++i;
      } else {
        while (true) {
          v->array.emplace_back();
          if (!value(&v->array.back())) return false;
          ws();
          if (i < s.size() && s[i] == ',') { ++i; continue; }
          if (i < s.size() && s[i] == ']') { ++i; break; }
          return fail("expected ',' or ']'");
        }
      }
    } else if (c == '"') {
      v->type = Value::Type::String;
      ok = str(&v->string);
    } else if (c == 't') {
      v->type = Value::Type::Bool;
      v->boolean = true;
      ok = literal("true");
    } else if (c == 'f') {
      v->type = Value::Type::Bool;
      ok = literal("false");
    } else if (c == 'n') {
      ok = literal("null");
    } else {
      const char* begin = s.c_str() + i;
      char* end = nullptr;
      v->type = Value::Type::Number;
      v->number = std::strtod(begin, &end);
      if (end == begin) return fail("invalid value");
      i += static_cast<size_t>(end - begin);
    }
    --depth;
    return ok;
  }
};

}  // namespace

bool parse(const std::string& text, Value* out, std::string* error) {
  Parser p(text);
  *out = Value{};
  bool ok = p.value(out);
  if (ok) {
    p.ws();
    if (p.i != text.size()) ok = p.fail("trailing characters");
  }
  if (!ok && error) *error = "JSON: " + p.err;
  return ok;
}

void Writer::comma() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
  }
}
void Writer::begin_object() { comma(); out_ += '{'; first_.push_back(true); }
void Writer::end_object() { out_ += '}'; first_.pop_back(); }
void Writer::begin_array() { comma(); out_ += '['; first_.push_back(true); }
void Writer::end_array() { out_ += ']'; first_.pop_back(); }
void Writer::key(const std::string& k) {
  comma();
  quoted(k);
  out_ += ':';
  after_key_ = true;
}
void Writer::number(double v) {
  comma();
  if (!std::isfinite(v)) { out_ += "null"; return; }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out_ += buf;
}
void Writer::integer(long long v) { comma(); out_ += std::to_string(v); }
void Writer::boolean(bool b) { comma(); out_ += b ? "true" : "false"; }
void Writer::string(const std::string& s) { comma(); quoted(s); }
void Writer::quoted(const std::string& s) {
  out_ += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') { out_ += '\\'; out_ += c; }
    else if (c == '\n') out_ += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); out_ += b; }
    else out_ += c;
  }
  out_ += '"';
}

}  // namespace cheetah::rpc::json
