/* e2e check, independent DDS peer: a late-joining Eclipse Cyclone DDS reader
 * (reliable, transient-local, keep-last 1) of fleet/section_profiles, types from
 * idl/roadfleet.idl by Cyclone's idlc. Waits for N distinct sections and prints one line
 * per section: section_id revision iri_m_per_km n_elevations n_vehicles sum_elevations_m.
 * Usage: cyclone_profile_dump DOMAIN N [TIMEOUT_S]; exit 0 when N sections arrived. */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "roadfleet.h"

#define MAX_SECTIONS 256
#define MAX_SAMPLES 32

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s DOMAIN N [TIMEOUT_S]\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const int n = atoi(argv[2]);
  const int timeout_s = argc > 3 ? atoi(argv[3]) : 30;
  if (n <= 0 || n > MAX_SECTIONS) return 2;
  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) return fprintf(stderr, "participant: %s\n", dds_strretcode(-pp)), 1;
  dds_entity_t topic = dds_create_topic(pp, &fleet_SectionProfile_desc, "fleet/section_profiles", NULL, NULL);
  if (topic < 0) return fprintf(stderr, "topic: %s\n", dds_strretcode(-topic)), 1;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_entity_t reader = dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) return fprintf(stderr, "reader: %s\n", dds_strretcode(-reader)), 1;

  static char ids[MAX_SECTIONS][128];
  static char lines[MAX_SECTIONS][256];
  int distinct = 0;
  void* samples[MAX_SAMPLES] = {NULL};
  dds_sample_info_t infos[MAX_SAMPLES];
  const dds_time_t deadline = dds_time() + DDS_SECS(timeout_s);
  while (distinct < n && dds_time() < deadline) {
    const dds_return_t got = dds_take(reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
    if (got < 0) return fprintf(stderr, "take: %s\n", dds_strretcode(-got)), 1;
    for (int j = 0; j < got; ++j) {
      if (!infos[j].valid_data) continue;
      const fleet_SectionProfile* s = samples[j];
      double sum = 0.0;
      for (uint32_t k = 0; k < s->elevations_m._length; ++k) sum += s->elevations_m._buffer[k];
      int slot = -1;
      for (int i = 0; i < distinct; ++i)
        if (strcmp(ids[i], s->section_id) == 0) slot = i;
      if (slot < 0 && distinct < MAX_SECTIONS) {
        slot = distinct++;
        snprintf(ids[slot], sizeof ids[slot], "%s", s->section_id);
      }
      if (slot >= 0)
        snprintf(lines[slot], sizeof lines[slot], "%s %u %.17g %u %u %.17g", s->section_id, s->revision,
                 s->iri_m_per_km, s->elevations_m._length, s->n_vehicles, sum);
    }
    dds_return_loan(reader, samples, got);
    if (distinct < n) dds_sleepfor(DDS_MSECS(20));
  }
  for (int i = 0; i < distinct; ++i) printf("%s\n", lines[i]);
  dds_delete(pp);
  if (distinct < n) {
    fprintf(stderr, "only %d of %d sections received\n", distinct, n);
    return 1;
  }
  return 0;
}
