#include "roadfleet/sqlite/migrations.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "roadfleet/sqlite/statement.h"
#include "roadfleet/sqlite/transaction.h"

namespace roadfleet::sqlite {

int user_version(Database& db) {
  Statement q(db, "PRAGMA user_version");
  return q.step() ? static_cast<int>(q.int64(0)) : 0;
}

int latest_version(const std::vector<Migration>& migrations) {
  for (std::size_t i = 0; i < migrations.size(); ++i)
    if (migrations[i].version != static_cast<int>(i + 1))
      throw std::logic_error("migration " + std::string(migrations[i].file) + ": version " +
                             std::to_string(migrations[i].version) + ", expected " + std::to_string(i + 1) +
                             " (migrations are numbered 1, 2, ... without gaps)");
  return static_cast<int>(migrations.size());
}

namespace {
// e.what() of an Error of `db` without its leading "<path>: ".
std::string detail(const Database& db, const Error& e) {
  const std::string what = e.what(), prefix = db.path().string() + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

void refuse_newer(Database& db, int version, int latest) {
  if (version > latest)
    throw SchemaError(db.path().string() + ": schema version " + std::to_string(version) +
                      " is newer than this program knows (" + std::to_string(latest) + "); use a newer roadfleet build");
}
}  // namespace

int migrate(Database& db, const std::vector<Migration>& migrations, int target_version) {
  const int latest = latest_version(migrations);
  int version = user_version(db);
  refuse_newer(db, version, latest);
  const int target = target_version > 0 ? std::min(target_version, latest) : latest;
  for (const auto& m : migrations) {
    if (m.version <= version || m.version > target) continue;
    try {
      Transaction tx(db);
      db.exec(m.sql);
      db.exec("PRAGMA user_version=" + std::to_string(m.version));
      tx.commit();
    } catch (const Error& e) {
      throw SchemaError(db.path().string() + ": migration " + std::string(m.file) + " failed, the " + db.kind() +
                        " stays at schema version " + std::to_string(version) + ": " + detail(db, e));
    }
    spdlog::debug("{}: applied schema migration {}", db.path().string(), m.file);
    version = m.version;
  }
  return version;
}

void require_latest(Database& db, const std::vector<Migration>& migrations) {
  const int latest = latest_version(migrations);
  const int version = user_version(db);
  refuse_newer(db, version, latest);
  if (version != latest)
    throw SchemaError(db.path().string() + ": schema version " + std::to_string(version) + " needs migrating to " +
                      std::to_string(latest) + "; open it read-write once");
}

namespace {
OpenOptions state_file_options(std::string kind) {
  OpenOptions o;
  o.kind = std::move(kind);
  o.create_parent_directories = true;
  o.check_integrity = true;  // a damaged state file fails at start, naming the file
  return o;
}
}  // namespace

StateFile::StateFile(const std::filesystem::path& file, std::string kind, const std::vector<Migration>& migrations)
    : Database(file, state_file_options(std::move(kind))) {
  migrate(*this, migrations);
}

}  // namespace roadfleet::sqlite
