-- fleet-solver state file, schema version 1: the passes it acked (accepted ones with their
-- fleet-pass/1 text, so that a restart segments them again; rejected ones with the
-- reason), the sections each pass covers, every section's revision and whether it needs
-- solving, and the vehicles' calibrations.
--
-- IF NOT EXISTS: files written before the schema was versioned (user_version 0) have
-- these tables already and are adopted as version 1 (their unused table `meta` stays).
-- calibrations.parameters: the values as text, "%.17g " each (exact round trip).

CREATE TABLE IF NOT EXISTS passes(
  pass_id TEXT PRIMARY KEY, vehicle_id TEXT NOT NULL, model TEXT NOT NULL, accepted INTEGER NOT NULL,
  reason TEXT NOT NULL DEFAULT '', received_unix_ns INTEGER NOT NULL, csv BLOB);

CREATE TABLE IF NOT EXISTS pass_sections(
  pass_id TEXT NOT NULL, section_id TEXT NOT NULL, PRIMARY KEY(pass_id, section_id));

CREATE TABLE IF NOT EXISTS sections(
  section_id TEXT PRIMARY KEY, revision INTEGER NOT NULL DEFAULT 0, dirty INTEGER NOT NULL DEFAULT 0,
  status TEXT NOT NULL DEFAULT '', iri_m_per_km REAL, n_passes INTEGER NOT NULL DEFAULT 0,
  n_vehicles INTEGER NOT NULL DEFAULT 0, updated_unix_ns INTEGER NOT NULL DEFAULT 0);

CREATE TABLE IF NOT EXISTS calibrations(
  vehicle_id TEXT PRIMARY KEY, model TEXT NOT NULL, parameters TEXT NOT NULL, n_sections INTEGER NOT NULL,
  objective REAL, revision INTEGER NOT NULL, updated_unix_ns INTEGER NOT NULL);
