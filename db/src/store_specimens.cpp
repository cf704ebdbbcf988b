// Store: specimens (and their corrections: edit in place or a new version) and methods.
#include <SQLiteCpp/Transaction.h>

#include <nlohmann/json.hpp>

#include "rig/common/reference.hpp"
#include "rig/common/specimen_json.hpp"
#include "rig/db/store.hpp"
#include "store_util.hpp"

namespace rig::db {

namespace {
constexpr const char* kSpecimenCols =
    "id, label, texture, sand_pct, silt_pct, clay_pct, plastic_limit_pct, liquid_limit_pct, "
    "water_content_pct, dry_mass_g, water_mass_g, container_diameter_mm, container_height_mm, "
    "height_mm, notes, created_at, supersedes_id, "
    "(SELECT MAX(n.id) FROM specimens n WHERE n.supersedes_id = specimens.id)";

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
  r.supersedes_id = detail::opt_int64(q.getColumn(16));
  r.superseded_by_id = detail::opt_int64(q.getColumn(17));
  return r;
}

// The stored columns of a specimen as JSON values, for comparing an edit with the stored
// row and for the audit log's before/after.
nlohmann::ordered_json columns_of(const common::Specimen& s) {
  auto j = common::specimen_fields_json(s);
  j["texture"] = common::normalize_texture(s.texture);
  return j;
}

// Binds the specimen's columns (the :names of kSpecimenValues / kSpecimenSet).
void bind_specimen(SQLite::Statement& q, const common::Specimen& s) {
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
}

Id insert_specimen(SQLite::Database& db, const common::Specimen& s, std::optional<Id> supersedes) {
  const auto now = detail::stamp();
  SQLite::Statement q(db,
                      "INSERT INTO specimens (label, texture, sand_pct, silt_pct, clay_pct, "
                      "plastic_limit_pct, liquid_limit_pct, water_content_pct, dry_mass_g, water_mass_g, "
                      "container_diameter_mm, container_height_mm, height_mm, notes, created_wall_ns, "
                      "created_at, supersedes_id) VALUES (:label, :texture, :sand, :silt, :clay, :pl, :ll, :w, :dry, "
                      ":water, :cd, :ch, :h, :notes, :ns, :at, :supersedes)");
  bind_specimen(q, s);
  q.bind(":ns", now.wall_ns);
  q.bind(":at", now.iso);
  detail::bind_opt(q, ":supersedes", supersedes);
  q.exec();
  return db.getLastInsertRowid();
}

void update_specimen(SQLite::Database& db, Id id, const common::Specimen& s) {
  SQLite::Statement q(db,
                      "UPDATE specimens SET label = :label, texture = :texture, sand_pct = :sand, silt_pct = :silt, "
                      "clay_pct = :clay, plastic_limit_pct = :pl, liquid_limit_pct = :ll, water_content_pct = :w, "
                      "dry_mass_g = :dry, water_mass_g = :water, container_diameter_mm = :cd, "
                      "container_height_mm = :ch, height_mm = :h, notes = :notes WHERE id = :id");
  bind_specimen(q, s);
  q.bind(":id", id);
  q.exec();
}

std::int64_t trials_using(SQLite::Database& db, Id specimen) {
  SQLite::Statement q(db, "SELECT count(*) FROM trials WHERE specimen_id = :id");
  q.bind(":id", specimen);
  q.executeStep();
  return q.getColumn(0).getInt64();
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
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  const Id id = insert_specimen(sql(), s, std::nullopt);
  nlohmann::json d = {{"specimen_id", id}, {"label", s.label}, {"texture", s.texture},
                      {"water_content_pct", s.water_content_pct}};
  audit_in_tx("specimen.added", d.dump(), std::nullopt);
  tx.commit();
  return id;
}

SpecimenEdit Store::edit_specimen(Id id, const common::Specimen& s) {
  common::validate(s);
  SQLite::Transaction tx(sql(), SQLite::TransactionBehavior::IMMEDIATE);
  const auto cur = specimen(id);
  if (!cur) throw StoreError("no specimen " + std::to_string(id));
  if (cur->superseded_by_id)
    throw StoreError("specimen " + std::to_string(id) + " is superseded by specimen " +
                     std::to_string(*cur->superseded_by_id) + ": edit that one");
  const auto before_all = columns_of(cur->specimen), after_all = columns_of(s);
  nlohmann::ordered_json before = nlohmann::ordered_json::object(), after = nlohmann::ordered_json::object();
  SpecimenEdit out;
  for (const auto& [k, v] : after_all.items()) {
    if (before_all[k] == v) continue;
    out.changed.push_back(k);
    before[k] = before_all[k];
    after[k] = v;
  }
  if (out.changed.empty()) return {SpecimenEdit::Kind::unchanged, id, {}};
  // A trial used the stored values: they stay its record (the trigger specimens_used_immutable
  // refuses the UPDATE too); the correction is a new row. Checked inside this IMMEDIATE
  // transaction, so rigd cannot begin a trial on it in between.
  const std::int64_t used_by = trials_using(sql(), id);
  nlohmann::ordered_json d = {{"specimen_id", id}};
  if (used_by > 0) {
    out.kind = SpecimenEdit::Kind::new_version;
    out.id = insert_specimen(sql(), s, id);
    d["new_specimen_id"] = out.id;
    d["trials_using_old"] = used_by;
  } else {
    out.kind = SpecimenEdit::Kind::in_place;
    out.id = id;
    update_specimen(sql(), id, s);
  }
  d["before"] = before;
  d["after"] = after;
  audit_in_tx(used_by > 0 ? "specimen.superseded" : "specimen.edited", d.dump(), std::nullopt);
  tx.commit();
  return out;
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
    // Compare parsed JSON so key order / number formatting of an older writer don't matter,
    // and a key added since (missing from its JSON) counts as its default, as method_from_json reads it.
    auto stored = nlohmann::json::parse(q.getColumn(1).getString());
    const auto defaults = nlohmann::json::parse(common::to_json(common::TestMethod{}));
    for (const auto& [key, value] : defaults.items())
      if (!stored.contains(key)) stored[key] = value;
    if (stored != nlohmann::json::parse(json))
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
