-- Schema version 2: query columns on the latest-state table, so that road, IRI and
-- bounding-box queries need no join over the revision history. The bounding box
-- (WGS84 degrees) is NULL until known (given with a record, or set from the road network).

ALTER TABLE sections ADD COLUMN road_id      TEXT;
ALTER TABLE sections ADD COLUMN iri_m_per_km REAL;
ALTER TABLE sections ADD COLUMN min_lat_deg  REAL;
ALTER TABLE sections ADD COLUMN min_lon_deg  REAL;
ALTER TABLE sections ADD COLUMN max_lat_deg  REAL;
ALTER TABLE sections ADD COLUMN max_lon_deg  REAL;

UPDATE sections SET
  road_id      = (SELECT r.road_id FROM section_revisions r
                  WHERE r.section_id = sections.section_id AND r.revision = sections.latest_revision),
  iri_m_per_km = (SELECT r.iri_m_per_km FROM section_revisions r
                  WHERE r.section_id = sections.section_id AND r.revision = sections.latest_revision);

CREATE INDEX sections_by_road ON sections (road_id);
CREATE INDEX sections_by_iri  ON sections (iri_m_per_km);
CREATE INDEX sections_by_lat  ON sections (min_lat_deg, max_lat_deg);
