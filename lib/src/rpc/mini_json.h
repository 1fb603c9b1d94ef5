// A small JSON reader and writer for instance and solution files (objects, arrays, numbers, strings, bools,
// null).  Not for the control path: it allocates freely.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace cheetah::rpc::json {

struct Value {
  enum class Type { Null, Bool, Number, String, Array, Object };
  Type type = Type::Null;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Value> array;
  std::vector<std::pair<std::string, Value>> object;

  const Value* find(const std::string& key) const;  // nullptr when absent or not an object
};

// Parses `text`; on failure returns false with a message that gives the byte offset.
bool parse(const std::string& text, Value* out, std::string* error);

// Incremental writer producing compact, valid JSON.
class Writer {
 public:
  void begin_object();
  void end_object();
  void begin_array();
  void end_array();
  void key(const std::string& k);
  void number(double v);  // non-finite numbers are written as null
  void integer(long long v);
  void string(const std::string& s);
  void boolean(bool b);
  const std::string& str() const { return out_; }

 private:
  void comma();
  void quoted(const std::string& s);
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool after_key_ = false;
};

}  // namespace cheetah::rpc::json
