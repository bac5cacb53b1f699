#pragma once
// Small helpers shared by the CLI's subcommands.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "midhmi/core/number_format.hpp"
#include "midhmi/geometry/quaternion.hpp"

namespace midhmi {
struct DecoderOptions;
}

namespace midhmi::cli {

class Args;

/// The Decoder's runtime options on a command line (decode.cpp), shared by
/// the commands that run a Decoder (decode, serve).
void add_decoder_options(Args& args);
DecoderOptions decoder_options(const Args& args);

/// "w,x,y,z" as a quaternion; UsageError naming the option otherwise.
Quatd parse_quaternion(const std::string& text, const std::string& what);

/// An output file written to a temporary name and renamed on commit(), so
/// that a failed run never leaves a partial file behind under the real
/// name. "-" writes to stdout; a device or a pipe (`/dev/null`, a FIFO) is
/// written in place.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  std::ostream& stream() { return to_stdout_ ? std::cout : file_; }
  void commit();

 private:
  bool to_stdout_ = false;
  bool direct_ = false;  ///< a device or a pipe: written in place
  bool committed_ = false;
  std::filesystem::path path_, temp_;
  std::ofstream file_;
};

}  // namespace midhmi::cli
