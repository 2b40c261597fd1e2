<?xml version="1.0" encoding="utf-8"?>
<!-- roadfleet DDS Security permissions of role 'profile-store': reads the solver's profiles and calibrations and the read queries, republishes the stored state, writes replies and health; reads health (the live stores sharing the queries, docs/decisions.md D26).
     Template: tools/security/make_certs.sh fills in the role certificate's subject and the
     validity and signs it with the permissions CA. Anything
     not allowed here is denied (default DENY): a new topic needs an entry in the roles that use it. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="roadfleet-profile-store">
      <subject_name>@SUBJECT_NAME@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics>
            <topic>fleet/section_profiles</topic>
            <topic>fleet/vehicle_calibrations</topic>
            <topic>fleet/query_replies</topic>
            <topic>fleet/health</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>fleet/section_profiles</topic>
            <topic>fleet/vehicle_calibrations</topic>
            <topic>fleet/queries</topic>
            <topic>fleet/health</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
