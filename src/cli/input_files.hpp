#pragma once
// The input files of a command: files as given, folders expanded to their
// files of the wanted kind in natural order ("session2" before "session10").
#include <filesystem>
#include <string>
#include <vector>

namespace midhmi::cli {

/// `extensions` e.g. {".h5", ".hdf5"}; `kind` names them in the error for a
/// folder without any (".h5 recordings"). InputError naming the option and
/// the item for a path that does not exist.
std::vector<std::filesystem::path> expand_inputs(const std::vector<std::string>& items, const std::vector<std::string>& extensions,
                                                 const std::string& kind, const std::string& option);

}  // namespace midhmi::cli
