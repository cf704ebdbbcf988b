#pragma once
// A specimen's stored fields as JSON, one key per field of common::Specimen with its unit in
// the name: the database's audit of a specimen edit (db) and a campaign task file (campaign)
// write the same record.
#include <nlohmann/json.hpp>

#include "rig/common/specimen.hpp"

namespace rig::common {

nlohmann::ordered_json specimen_fields_json(const Specimen& s);
// Throws nlohmann::json::exception naming the missing or mistyped key.
Specimen specimen_from_fields_json(const nlohmann::json& j);

}  // namespace rig::common
