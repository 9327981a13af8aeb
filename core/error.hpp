// The one error type for bad input: it names the file, the field and the problem, so the
// command line can print a single clear line and exit 2.
#pragma once

#include <stdexcept>
#include <string>

namespace omnitraj {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string problem)
      : std::runtime_error(compose(file, field, problem)),
        file_(std::move(file)),
        field_(std::move(field)),
        problem_(std::move(problem)) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string compose(const std::string& file, const std::string& field,
                             const std::string& problem) {
    // A command-line option has no file: the message starts with the option's name.
    std::string s = file;
    if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
    return (s.empty() ? "" : s + ": ") + problem;
  }
  std::string file_, field_, problem_;
};

}  // namespace omnitraj
