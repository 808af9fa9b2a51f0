// Files (files.cpp).
#pragma once

#include <filesystem>
#include <string>

namespace symgrasp {

/// Writes `content` to `path` through a temporary file in the same folder (`path` + ".tmpPID.N")
/// and a rename, so that a killed run never leaves a half-written file. Creates missing parent
/// folders. On any failure the temporary is removed and an InputError names the path with the
/// system's reason ("cannot write F: No space left on device"): a full disk or an unwritable
/// folder is the user's to fix (exit 2).
void write_file_atomic(const std::string& path, const std::string& content);
/// Appends `content` to `path` (created if missing) in one write, checked to the last byte and
/// flushed to the disk (fdatasync) before it returns; InputError with the system's reason otherwise.
void append_file(const std::string& path, const std::string& content);
/// True for the names write_file_atomic gives its temporaries (what `--resume` clears away).
bool is_temporary_file(const std::string& name);

}  // namespace symgrasp
