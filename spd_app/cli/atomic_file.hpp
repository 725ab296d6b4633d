#pragma once
// Durable, all-or-nothing file writes: after a crash (kill -9, power loss) a reader finds the
// old contents or the new ones, never a mix or a truncated file.
#include <filesystem>
#include <string_view>

namespace spd::cli {

// The temporary that write_file_atomic writes before the rename: ".<name>.tmp-<pid>" beside
// path (same directory, so the rename cannot cross file systems; the pid keeps two processes
// writing the same file apart). Also for writers that produce the file by other means.
std::filesystem::path temporary_path(const std::filesystem::path& path);
// Whether a file name has temporary_path's form: what a killed writer leaves behind.
bool is_temporary_name(std::string_view filename);
// Writes a temporary file in path's directory, fsyncs it, renames it over path and fsyncs the
// directory. Throws std::runtime_error naming the path and the system error.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);
// Writes (create or truncate) and fsyncs one file, without the rename: for files inside a
// directory that is itself renamed into place afterwards.
void write_file_synced(const std::filesystem::path& path, std::string_view bytes);
// Makes the directory's entries (creations, renames) durable.
void fsync_directory(const std::filesystem::path& dir);
// The whole file; throws std::runtime_error when it cannot be read.
std::string read_file(const std::filesystem::path& path);

}  // namespace spd::cli
