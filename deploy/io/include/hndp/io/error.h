// The error model above the real-time paths (docs/ARCHITECTURE.md, "Errors").
// The runtime and the bridge's cycle code return Status; the trainer, deploy
// and the programs throw one of these two:
//   hndp::InputError  something the user can fix: a file, a field, a line, a
//                     flag. Programs print it and exit 2.
//   hndp::Error       anything else (a failed write, a broken invariant).
//                     Programs print the message and exit 3.
#pragma once

#include <stdexcept>
#include <string>

namespace hndp {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InputError : public Error {
 public:
  // `message` already names its source ("data/x.csv:3: column 2 ...").
  explicit InputError(const std::string& message) : Error(message) {}
  // what() is "<file>:<line>: <field>: <message>"; an empty file or field
  // and a line <= 0 are left out.
  InputError(std::string file, int line, std::string field, const std::string& message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_, field_;
  int line_ = 0;
};

}  // namespace hndp
