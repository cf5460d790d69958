// Boost.Serialization archives (text, XML, binary) of a TableSet (a Table is a set of one), with
// class versions so that later releases keep reading today's archives.
#pragma once
#include <filesystem>
#include <span>
#include <string>

#include "hjtab/tables/table.hpp"

namespace hjtab::formats {

enum class ArchiveKind { kText, kXml, kBinary };

// Version of the TableSet record written now; loading accepts 1 .. this.
inline constexpr unsigned kArchiveVersion = 1;

std::string save_archive_bytes(const TableSet& set, ArchiveKind kind);
void save_archive(const std::filesystem::path& path, const TableSet& set, ArchiveKind kind);
void save_archive(const std::filesystem::path& path, const Table& table, ArchiveKind kind);

// Loads and validates; any malformed, truncated or newer archive throws hjtab::Error (kFormat)
// naming `name` (the file) and what was wrong.
TableSet load_archive_bytes(std::span<const unsigned char> bytes, ArchiveKind kind, const std::string& name);
TableSet load_archive(const std::filesystem::path& path, ArchiveKind kind);

}  // namespace hjtab::formats
