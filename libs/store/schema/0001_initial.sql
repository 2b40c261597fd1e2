-- roadfleet profile store, schema version 1: every revision of every section profile and
-- vehicle calibration, and a pointer to the latest revision of each.
--
-- Encodings: *_blob columns hold IEEE-754 doubles in little-endian byte order, 8 bytes per
-- value; *_list columns hold strings joined with '\n' (ids never contain newlines).

CREATE TABLE section_revisions (
  section_id          TEXT    NOT NULL,
  revision            INTEGER NOT NULL CHECK (revision >= 0),
  road_id             TEXT    NOT NULL,
  direction           TEXT    NOT NULL,
  start_m             REAL    NOT NULL,
  end_m               REAL    NOT NULL,
  spacing_m           REAL    NOT NULL,
  elevations_blob     BLOB    NOT NULL,
  band_spread_blob    BLOB    NOT NULL,
  band_uncertainty_m  REAL    NOT NULL,
  iri_m_per_km        REAL    NOT NULL,
  iso8608_class       TEXT    NOT NULL,
  n_vehicles          INTEGER NOT NULL,
  n_passes            INTEGER NOT NULL,
  vehicle_ids_list    TEXT    NOT NULL,
  updated_unix_ns     INTEGER NOT NULL,
  stored_unix_ns      INTEGER NOT NULL,
  PRIMARY KEY (section_id, revision)
);

CREATE TABLE sections (
  section_id       TEXT    PRIMARY KEY,
  latest_revision  INTEGER NOT NULL,
  FOREIGN KEY (section_id, latest_revision) REFERENCES section_revisions (section_id, revision)
);

CREATE TABLE calibration_revisions (
  vehicle_id            TEXT    NOT NULL,
  revision              INTEGER NOT NULL CHECK (revision >= 0),
  model                 TEXT    NOT NULL,
  parameter_names_list  TEXT    NOT NULL,
  parameters_blob       BLOB    NOT NULL,
  n_sections            INTEGER NOT NULL,
  objective             REAL    NOT NULL,
  updated_unix_ns       INTEGER NOT NULL,
  stored_unix_ns        INTEGER NOT NULL,
  PRIMARY KEY (vehicle_id, revision)
);

CREATE TABLE vehicles (
  vehicle_id       TEXT    PRIMARY KEY,
  latest_revision  INTEGER NOT NULL,
  FOREIGN KEY (vehicle_id, latest_revision) REFERENCES calibration_revisions (vehicle_id, revision)
);
