<?xml version="1.0" encoding="UTF-8" ?>
<!--
  roadfleet Fast DDS 2.9 XML profiles: transports, participants and per-topic QoS.

  Profile names are used from code only through roadfleet/transport/names.h
  (single source of truth); keep the two in step. Code never sets QoS itself.

  Notes (see docs/topics.md, "Fast DDS 2.9 on these machines"):
  - Keyed state topics need explicit resource limits (default 10 instances). Fast DDS
    requires max_samples >= max_instances * max_samples_per_instance, and
    history depth <= max_samples_per_instance, or create_datawriter returns null.
  - Late joiners see stored state only if writer AND reader are reliable and
    transient-local.
  - No multicast on lo: discovery is unicast to initialPeersList 127.0.0.1, over the
    whitelisted loopback interface. All participants of a domain must use the same
    transport profile (2.9 does not bridge SHM-only and UDP-only participants).
  - historyMemoryPolicy PREALLOCATED_WITH_REALLOC: our sequences are unbounded and the
    generated "max size" assumes 100 elements; payloads grow as needed. Nothing here caps a
    sample's size: Fast DDS 2.9 delivers a 100 MB sample, and a REALLOC pool keeps the grown
    payload for good. The readers of what services take from the network (passes, acks,
    section profiles, calibrations, queries) are therefore DYNAMIC: each payload is freed
    once taken, and the services reject oversized samples themselves (README "Hostile
    input and load").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDPv4 on loopback only. Larger socket buffers help 1 MB fragmented passes. -->
      <transport_descriptor>
        <transport_id>rf_udp_loopback_transport</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- participant ids probed on each initial peer: up to 32 participants per host/domain -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <!-- Shared memory with a 16 MiB segment (default 512 KiB is ~8x slower for 1 MiB samples). -->
      <transport_descriptor>
        <transport_id>rf_shm_16mib_transport</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <port_queue_capacity>1024</port_queue_capacity>
      </transport_descriptor>
      <!-- Shared memory only, 16 MiB segment, 4 MiB messages: a 1 MB pass is one SHM buffer
           (with UDP in the same participant every sample is cut to 64 kB fragments). -->
      <transport_descriptor>
        <transport_id>rf_shm_only_transport</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <maxMessageSize>4194304</maxMessageSize>
        <port_queue_capacity>512</port_queue_capacity>
      </transport_descriptor>
      <!-- LAN: UDPv4 on every interface (no whitelist; dds.yaml network.interfaces narrows it).
           1 MB passes travel as ~16 fragments of 64 kB: 4 MiB socket buffers hold a few passes
           in flight (the kernel caps them at net.core.rmem_max / wmem_max). -->
      <transport_descriptor>
        <transport_id>rf_udp_lan_transport</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <!-- Cellular: TCPv4. Vehicles connect out to the depot (NAT lets outgoing connections
           through); the depot's participants listen, each on its own port (dds.yaml
           network.tcp_ports, ROADFLEET_DDS_TCP_PORT; set by libs/transport, D21). Keep-alives
           find a dead link within 15 s so the connection is opened again when it returns. -->
      <transport_descriptor>
        <transport_id>rf_tcp_transport</transport_id>
        <type>TCPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <keep_alive_frequency_ms>5000</keep_alive_frequency_ms>
        <keep_alive_timeout_ms>15000</keep_alive_timeout_ms>
        <enable_tcp_nodelay>true</enable_tcp_nodelay>
      </transport_descriptor>
      <!-- The discovery server's TCP listener: 11811 unless network.discovery_server names another port. -->
      <transport_descriptor>
        <transport_id>rf_tcp_discovery_server_transport</transport_id>
        <type>TCPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <keep_alive_frequency_ms>5000</keep_alive_frequency_ms>
        <keep_alive_timeout_ms>15000</keep_alive_timeout_ms>
        <enable_tcp_nodelay>true</enable_tcp_nodelay>
        <listening_ports><port>11811</port></listening_ports>
      </transport_descriptor>
    </transport_descriptors>

    <!-- ================= participants ================= -->

    <!-- UDP only, loopback only: works in containers, across users, and with Cyclone DDS. -->
    <participant profile_name="rf_participant_udp_loopback">
      <rtps>
        <name>roadfleet</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <ignore_non_matching_locators>true</ignore_non_matching_locators>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rf_udp_loopback_transport</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- Shared memory (16 MiB segment) for data, UDP loopback for discovery. Same host only;
         every participant of the domain must use this profile. -->
    <participant profile_name="rf_participant_shm_udp">
      <rtps>
        <name>roadfleet</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <ignore_non_matching_locators>true</ignore_non_matching_locators>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rf_shm_16mib_transport</transport_id>
          <transport_id>rf_udp_loopback_transport</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- Shared memory only (discovery too, over SHM). Same host and same user only; fastest
         for large samples. Every participant of the domain must use this profile. -->
    <participant profile_name="rf_participant_shm_only">
      <rtps>
        <name>roadfleet</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rf_shm_only_transport</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- LAN (depot and vehicles on one routed/bridged network, e.g. the depot yard's Wi-Fi):
         UDPv4 on the real interfaces, SPDP announcements to the default multicast group
         (239.255.0.1), endpoint discovery and data unicast. Every host of the domain uses it. -->
    <participant profile_name="rf_participant_udp_lan">
      <rtps>
        <name>roadfleet</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rf_udp_lan_transport</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- Cellular, every participant except the discovery server: a discovery CLIENT of the
         depot's server over TCPv4 (no multicast, no UDP). The server's address and port here
         are placeholders: dds.yaml network.discovery_server (ROADFLEET_DDS_DISCOVERY_SERVER)
         sets them; the prefix must equal rf_participant_discovery_server's. The lease is
         long so that a link that drops for less than 30 s does not unmatch the vehicle. -->
    <participant profile_name="rf_participant_tcp_client">
      <rtps>
        <name>roadfleet</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="72.66.00.5f.64.65.70.6f.74.00.00.01">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <tcpv4>
                      <address>127.0.0.1</address>
                      <physical_port>11811</physical_port>
                      <port>11811</port>
                    </tcpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <clientAnnouncementPeriod><sec>1</sec></clientAnnouncementPeriod>
            <leaseDuration><sec>30</sec></leaseDuration>
            <leaseAnnouncement><sec>5</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rf_tcp_transport</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- Cellular: the depot's discovery SERVER (services/discovery-server), TCPv4 on every
         interface, port 11811 or the one of network.discovery_server. -->
    <participant profile_name="rf_participant_discovery_server">
      <rtps>
        <name>roadfleet-discovery-server</name>
        <prefix>72.66.00.5f.64.65.70.6f.74.00.00.01</prefix>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>30</sec></leaseDuration>
            <leaseAnnouncement><sec>5</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <tcpv4>
                <address>0.0.0.0</address>
                <physical_port>11811</physical_port>
                <port>11811</port>
              </tcpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>rf_tcp_discovery_server_transport</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- ================= fleet/passes: reliable, keep-all, transient-local, ~1 MB samples ================= -->
    <!-- Unkeyed: one instance. Keep-all blocks write() up to max_blocking_time when 16 passes
         are unacknowledged. Asynchronous publication sends fragments from a thread.
         Transient-local (docs/decisions.md D26): every fleet-solver stores every pass, and a
         solver whose reader matches an agent after one solver acked a pass (the agent resends
         only unacked passes) still gets it from the agent's history, which keeps the last 16
         samples (acknowledged ones are dropped only to make room). -->
    <data_writer profile_name="rf_passes_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>16</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>2</allocated_samples>
          <!-- payloads beyond the history still held by the async sender / in flight -->
          <extra_samples>16</extra_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>10</sec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rf_passes_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>16</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>2</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </data_reader>

    <!-- ================= fleet/pass_acks: reliable, keyed by pass_id ================= -->
    <!-- Volatile: an agent that restarts republishes unacked passes and is acked again.
         Writers do not unregister acked instances: with Fast DDS 2.9.1 a reliable reader
         received nothing after the first unregister (docs/topics.md, D24). -->
    <data_writer profile_name="rf_pass_acks_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rf_pass_acks_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </data_reader>

    <!-- ================= fleet/section_profiles: reliable, transient-local, keep-last 1, keyed ================= -->
    <!-- Up to 20000 sections (about 2000 km of road in both directions at 100 m). -->
    <data_writer profile_name="rf_section_profiles_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>20000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>100</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>5</sec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>200000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rf_section_profiles_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>20000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>100</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </data_reader>

    <!-- ================= fleet/vehicle_calibrations: reliable, transient-local, keep-last 1, keyed ================= -->
    <data_writer profile_name="rf_vehicle_calibrations_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>5000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>32</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>5</sec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rf_vehicle_calibrations_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>5000</max_samples>
          <max_instances>5000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>32</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </data_reader>

    <!-- ================= fleet/queries: reliable, volatile, keep-last 64 (unkeyed) ================= -->
    <data_writer profile_name="rf_queries_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rf_queries_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </data_reader>

    <!-- ================= fleet/admin_queries (resolve): as fleet/queries ================= -->
    <data_writer profile_name="rf_admin_queries_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rf_admin_queries_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>8</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ================= fleet/query_replies: reliable, volatile, keep-last 64; replies may be large ================= -->
    <data_writer profile_name="rf_query_replies_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>5</sec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="rf_query_replies_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- ================= fleet/health: reliable, transient-local, keep-last 1, keyed by service_id ================= -->
    <!-- Transient-local so that fleetctl sees the last status of every live service at once.
         Liveliness MANUAL_BY_TOPIC with a 2 s lease: the service's HealthPublisher asserts it
         every 0.5 s (and with every sample), so a service whose process died (SIGKILL, power)
         is "not alive" to every health reader within 2 s; the fleet-solvers and
         profile-stores share their work among the live ones of their kind by it
         (services/common peer_watch.h, docs/decisions.md D26). Not AUTOMATIC: in Fast DDS 2.9
         any live AUTOMATIC writer of a domain kept every remote AUTOMATIC writer alive
         (Fast-DDS #4373, fixed in 2.10+ by PR #4501): a killed store was noticed only when
         its participant's 10 s lease ran out. -->
    <data_writer profile_name="rf_health_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>2</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- The reader asks for the same kind and lease: Fast DDS 2.9 watches a writer's
         liveliness only for readers with a finite lease. -->
    <data_reader profile_name="rf_health_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>2</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
