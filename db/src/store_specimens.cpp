// Store: specimens and methods.
#include <SQLiteCpp/Transaction.h>

#include <nlohmann/json.hpp>

#include "rig/common/reference.hpp"
#include "rig/db/store.hpp"
#include "store_util.hpp"

namespace rig::db {

namespace {
constexpr const char* kSpecimenCols =
    "id, label, texture, sand_pct, silt_pct, clay_pct, plastic_limit_pct, liquid_limit_pct, "
    "water_content_pct, dry_mass_g, water_mass_g, container_diameter_mm, container_height_mm, "
    "height_mm, notes, created_at";

SpecimenRecord read_specimen(SQLite::Statement& q) {
  SpecimenRecord r;
  auto& s = r.specimen;
  r.id = q.getColumn(0).getInt64();
  s.label = q.getColumn(1).getString();
  s.texture = q.getColumn(2).getString();
  s.sand_pct = q.getColumn(3).getDouble();
  s.silt_pct = q.getColumn(4).getDouble();
  s.clay_pct = q.getColumn(5).getDouble();
  s.plastic_limit_pct = q.getColumn(6).getDouble();
  s.liquid_limit_pct = q.getColumn(7).getDouble();
  s.water_content_pct = q.getColumn(8).getDouble();
  s.dry_mass_g = q.getColumn(9).getDouble();
  s.water_mass_g = q.getColumn(10).getDouble();
  s.container.diameter_mm = q.getColumn(11).getDouble();
  s.container.height_mm = q.getColumn(12).getDouble();
  s.height_mm = q.getColumn(13).getDouble();
  s.notes = q.getColumn(14).getString();
  r.created_at = q.getColumn(15).getString();
  return r;
}

MethodRecord read_method(SQLite::Statement& q) {
  MethodRecord r;
  r.id = q.getColumn(0).getInt64();
  r.json = q.getColumn(1).getString();
  r.created_at = q.getColumn(2).getString();
  r.method = common::method_from_json(r.json);
  return r;
}
}  // namespace

Id Store::add_specimen(const common::Specimen& s) {
  common::validate(s);
  const auto now = detail::stamp();
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  SQLite::Statement q(sql(),
                      "INSERT INTO specimens (label, texture, sand_pct, silt_pct, clay_pct, "
                      "plastic_limit_pct, liquid_limit_pct, water_content_pct, dry_mass_g, water_mass_g, "
                      "container_diameter_mm, container_height_mm, height_mm, notes, created_wall_ns, "
                      "created_at) VALUES (:label, :texture, :sand, :silt, :clay, :pl, :ll, :w, :dry, "
                      ":water, :cd, :ch, :h, :notes, :ns, :at)");
  q.bind(":label", s.label);
  q.bind(":texture", common::normalize_texture(s.texture));  // "Sandy Loam " is sandy loam: one series
  q.bind(":sand", s.sand_pct);
  q.bind(":silt", s.silt_pct);
  q.bind(":clay", s.clay_pct);
  q.bind(":pl", s.plastic_limit_pct);
  q.bind(":ll", s.liquid_limit_pct);
  q.bind(":w", s.water_content_pct);
  q.bind(":dry", s.dry_mass_g);
  q.bind(":water", s.water_mass_g);
  q.bind(":cd", s.container.diameter_mm);
  q.bind(":ch", s.container.height_mm);
  q.bind(":h", s.height_mm);
  q.bind(":notes", s.notes);
  q.bind(":ns", now.wall_ns);
  q.bind(":at", now.iso);
  q.exec();
  const Id id = sql().getLastInsertRowid();
  nlohmann::json d = {{"specimen_id", id}, {"label", s.label}, {"texture", s.texture},
                      {"water_content_pct", s.water_content_pct}};
  audit_in_tx("specimen.added", d.dump(), std::nullopt);
  tx.commit();
  return id;
}

std::optional<SpecimenRecord> Store::specimen(Id id) {
  SQLite::Statement q(sql(), std::string("SELECT ") + kSpecimenCols + " FROM specimens WHERE id = :id");
  q.bind(":id", id);
  if (!q.executeStep()) return std::nullopt;
  return read_specimen(q);
}

std::vector<SpecimenRecord> Store::list_specimens() {
  SQLite::Statement q(sql(), std::string("SELECT ") + kSpecimenCols + " FROM specimens ORDER BY id");
  std::vector<SpecimenRecord> out;
  while (q.executeStep()) out.push_back(read_specimen(q));
  return out;
}

Id Store::ensure_method(const common::TestMethod& m) {
  common::validate(m);
  const std::string json = common::to_json(m);
  // Stored already? (No write lock needed, so this also works on a read-only database.)
  auto lookup = [&]() -> std::optional<Id> {
    SQLite::Statement q(sql(), "SELECT id, json FROM methods WHERE name = :name AND version = :version");
    q.bind(":name", m.name);
    q.bind(":version", m.version);
    if (!q.executeStep()) return std::nullopt;
    // Compare parsed JSON so key order / number formatting of an older writer don't matter.
    if (nlohmann::json::parse(q.getColumn(1).getString()) != nlohmann::json::parse(json))
      throw StoreError("method '" + m.name + "' v" + std::to_string(m.version) +
                       " is already stored with different content: methods are immutable, "
                       "give the changed method a new version");
    return q.getColumn(0).getInt64();
  };
  if (auto id = lookup()) return *id;
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  if (auto id = lookup()) return *id;  // another connection inserted it meanwhile
  const auto now = detail::stamp();
  SQLite::Statement ins(sql(), "INSERT INTO methods (name, version, json, created_wall_ns, created_at) "
                               "VALUES (:name, :version, :json, :ns, :at)");
  ins.bind(":name", m.name);
  ins.bind(":version", m.version);
  ins.bind(":json", json);
  ins.bind(":ns", now.wall_ns);
  ins.bind(":at", now.iso);
  ins.exec();
  const Id id = sql().getLastInsertRowid();
  nlohmann::json d = {{"method_id", id}, {"name", m.name}, {"version", m.version}};
  audit_in_tx("method.added", d.dump(), std::nullopt);
  tx.commit();
  return id;
}

std::optional<MethodRecord> Store::method(Id id) {
  SQLite::Statement q(sql(), "SELECT id, json, created_at FROM methods WHERE id = :id");
  q.bind(":id", id);
  if (!q.executeStep()) return std::nullopt;
  return read_method(q);
}

std::optional<MethodRecord> Store::find_method(std::string_view name, std::optional<int> version) {
  SQLite::Statement q(sql(), version ? "SELECT id, json, created_at FROM methods WHERE name = :name AND version = :version"
                                     : "SELECT id, json, created_at FROM methods WHERE name = :name "
                                       "ORDER BY version DESC LIMIT 1");
  q.bind(":name", std::string(name));
  if (version) q.bind(":version", *version);
  if (!q.executeStep()) return std::nullopt;
  return read_method(q);
}

std::vector<MethodRecord> Store::list_methods() {
  SQLite::Statement q(sql(), "SELECT id, json, created_at FROM methods ORDER BY name, version");
  std::vector<MethodRecord> out;
  while (q.executeStep()) out.push_back(read_method(q));
  return out;
}

}  // namespace rig::db
