/* Known SectionProfile values shared by the Fast DDS publisher (C++) and the Cyclone DDS
 * subscriber (C) of the interop test. Section i of n:
 *   section_id   "IX/fwd/<i>", road_id "IX", direction "fwd"
 *   start_m      100 i, end_m 100 (i+1), spacing_m 0.25
 *   elevations_m k = 0 .. len-1: 1e-3 sin(0.05 k + i); len = 400 + i, except the
 *                last section with 12000 values (96 kB, fragmented over UDP)
 *   iri_m_per_km 1 + 0.25 i, n_passes 10 + i, revision 3, vehicle_ids {"veh-a","veh-b"}
 *   iri_low_m_per_km 0.9 IRI, iri_high_m_per_km 1.2 IRI, flags "few_vehicles" (the fields
 *   appended after updated_unix_ns)
 */
#ifndef ROADFLEET_INTEROP_VALUES_H
#define ROADFLEET_INTEROP_VALUES_H
#include <math.h>

static inline unsigned interop_elevation_count(int i, int n) { return i == n - 1 ? 12000u : 400u + (unsigned)i; }
static inline double interop_elevation(int i, unsigned k) { return 1e-3 * sin(0.05 * (double)k + (double)i); }
static inline double interop_iri(int i) { return 1.0 + 0.25 * (double)i; }

#endif
