-- Schema version 3: one meaning of "uncertainty" (docs/formats.md, docs/topics.md).
-- The passes' spread about the consensus profile is named a spread (pass_spread_*), and
-- each revision carries the 90 % interval of its IRI (libs/pipeline iri_interval.h; NULL
-- for revisions stored before it existed) and its flags (';'-separated, e.g. few_vehicles).

ALTER TABLE section_revisions RENAME COLUMN band_spread_blob TO pass_spread_blob;
ALTER TABLE section_revisions RENAME COLUMN band_uncertainty_m TO pass_spread_rms_m;
ALTER TABLE section_revisions ADD COLUMN iri_low_m_per_km  REAL;
ALTER TABLE section_revisions ADD COLUMN iri_high_m_per_km REAL;
ALTER TABLE section_revisions ADD COLUMN flags_list        TEXT NOT NULL DEFAULT '';
