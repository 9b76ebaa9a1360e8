#pragma once
/**
 * @file atomic_file.h
 * @brief Writing a whole file so that readers see either the old content or the new one, never a
 * half-written file (a crash or a full disk in the middle leaves the old file untouched).
 */
#include <string>

namespace yamabico_rl {

/**
 * @brief Writes @p bytes to @p path atomically.
 *
 * The bytes go to a uniquely named temporary file in the same directory as @p path (so that the
 * final rename never crosses file systems), which is flushed and fsync'ed, then renamed over
 * @p path; the directory is fsync'ed too so the rename itself survives a power cut. On any failure
 * the temporary file is removed and the previous content of @p path is left as it was.
 *
 * @throws std::runtime_error with a message naming the path and the system error (for example a
 *         missing directory, no permission, disk full).
 */
void writeFileAtomically(const std::string& path, const std::string& bytes);

/**
 * @brief Creates directory @p dir and every missing parent (mode 0755), like `mkdir -p`; existing ones
 * are fine. The policy savers (trainer, q_policy) call it before writing.
 * @throws std::runtime_error naming the directory that could not be made and the system error, also
 *         when a path component exists but is not a directory.
 */
void makeDirectories(const std::string& dir);

}  // namespace yamabico_rl
