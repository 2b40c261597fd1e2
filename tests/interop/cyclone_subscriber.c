/* Interop test, Cyclone DDS side: a late-joining reliable + transient-local reader of
 * fleet/section_profiles (types from idl/roadfleet.idl by Cyclone's idlc). Waits for N
 * distinct sections, validates them against interop_values.h and prints a summary.
 * Usage: interop_cyclone_subscriber DOMAIN N [TIMEOUT_S]
 * Exit 0 when all N arrived with the expected values. */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "interop_values.h"
#include "roadfleet.h"

#define MAX_SAMPLES 64

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s DOMAIN N [TIMEOUT_S]\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const int n = atoi(argv[2]);
  const int timeout_s = argc > 3 ? atoi(argv[3]) : 30;

  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-pp));
    return 1;
  }
  dds_entity_t topic = dds_create_topic(pp, &fleet_SectionProfile_desc, "fleet/section_profiles", NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "dds_create_topic: %s\n", dds_strretcode(-topic));
    return 1;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_entity_t reader = dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) {
    fprintf(stderr, "dds_create_reader: %s\n", dds_strretcode(-reader));
    return 1;
  }

  char* seen = calloc((size_t)n, 1);
  int distinct = 0, errors = 0, total = 0;
  void* samples[MAX_SAMPLES] = {NULL};
  dds_sample_info_t infos[MAX_SAMPLES];
  const dds_time_t deadline = dds_time() + DDS_SECS(timeout_s);
  while (distinct < n && dds_time() < deadline) {
    const dds_return_t got = dds_take(reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
    if (got < 0) {
      fprintf(stderr, "dds_take: %s\n", dds_strretcode(-got));
      return 1;
    }
    for (int j = 0; j < got; ++j) {
      if (!infos[j].valid_data) continue;
      const fleet_SectionProfile* s = samples[j];
      ++total;
      int i = -1;
      if (sscanf(s->section_id, "IX/fwd/%d", &i) != 1 || i < 0 || i >= n) {
        fprintf(stderr, "unexpected section_id '%s'\n", s->section_id);
        ++errors;
        continue;
      }
      int bad = 0;
      if (fabs(s->iri_m_per_km - interop_iri(i)) > 1e-12) bad = 1;
      if (strcmp(s->road_id, "IX") != 0 || s->n_passes != (uint32_t)(10 + i) || s->revision != 3) bad = 1;
      if (s->elevations_m._length != interop_elevation_count(i, n)) bad = 1;
      for (uint32_t k = 0; !bad && k < s->elevations_m._length; ++k)
        if (fabs(s->elevations_m._buffer[k] - interop_elevation(i, k)) > 1e-15) bad = 1;
      if (s->vehicle_ids._length != 2 || strcmp(s->vehicle_ids._buffer[1], "veh-b") != 0) bad = 1;
      if (fabs(s->iri_low_m_per_km - 0.9 * interop_iri(i)) > 1e-12 ||
          fabs(s->iri_high_m_per_km - 1.2 * interop_iri(i)) > 1e-12 || strcmp(s->flags, "few_vehicles") != 0)
        bad = 1;
      if (bad) {
        fprintf(stderr, "section %s: wrong values (iri %.6f, %u elevations)\n", s->section_id, s->iri_m_per_km,
                s->elevations_m._length);
        ++errors;
      } else if (!seen[i]) {
        seen[i] = 1;
        ++distinct;
      }
    }
    if (got > 0) dds_return_loan(reader, samples, got);
    else dds_sleepfor(DDS_MSECS(10));
  }
  printf("cyclone subscriber: %d/%d sections valid, %d samples, %d errors\n", distinct, n, total, errors);
  free(seen);
  dds_delete(pp);
  return (distinct == n && errors == 0) ? 0 : 1;
}
