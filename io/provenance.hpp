// rockcut: where an output came from (program, version, git hash, build, host, date).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace rockcut {

namespace h5 {
class File;
}

// Keys: program, version, git_hash, build_type, compiler, host, date_utc (ISO 8601).
// Extra command-line details may be added by the caller (e.g. "command").
nlohmann::json provenance(const std::string& program = "rockcut");

// Writes every key of a flat provenance object as a string attribute of obj.
void write_provenance_attrs(h5::File& file, const std::string& obj, const nlohmann::json& prov);

// ISO 8601 UTC time stamp, e.g. "2024-05-01T12:00:00Z".
std::string utc_now_iso8601();

}  // namespace rockcut
