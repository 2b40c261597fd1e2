<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS 0.10 on loopback only, no multicast, unicast discovery to 127.0.0.1:
     matches the Fast DDS profile rf_participant_udp_loopback (config/dds/qos_profiles.xml). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
