<?xml version="1.0" encoding="UTF-8"?>
<!--
  configs/dds/lan.xml: for real fleets on a robot network, one robot per computer. Tests use it
  only inside network namespaces of their own (deploy/netfleet.sh): it sends discovery
  multicast (239.255.0.1) out of every interface, so it is never the default and never used on
  this machine's own interfaces. Development scripts use loopback.xml.

  Transport: UDPv4 on every interface, no shared memory (no SHM transport, data sharing off).
  Peers are on other computers, and a daemon killed while it holds a shared-memory lock would
  make a monitor or tool on the same computer abort (loopback.xml says more). Discovery is Fast
  DDS's default SPDP over multicast, so robots on one LAN find each other without a peer list.
  With DDS Security (a mission's security: section) list every robot's and the monitor's address
  as initial peers too (an initialPeersList after the discovery_config): over multicast alone a
  pair of robots stayed unauthenticated in 2 of 3 drills (README "DDS Security").
  Select it on each robot with
    FASTRTPS_DEFAULT_PROFILES_FILE=/path/to/configs/dds/lan.xml
  (Fast DDS 2.9 reads only that variable) or dodge-agent --dds-profile, and the same domain id
  everywhere.

  The QoS block between "qos:begin" and "qos:end" must stay identical to the one in
  loopback.xml (tests/system/dds_smoke_test.cpp checks it).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- sendBufferSize: a peer out of range makes the kernel queue every datagram to it until
           ARP gives up (3 s), up to net.ipv4.neigh.*.unres_qlen_bytes (208 KiB) per peer, and those
           datagrams count against the sending socket. Fast DDS sends to every peer through one
           socket, so with the kernel's default buffer (208 KiB) one unreachable peer filled it and
           every send of the node, to reachable peers too, waited: in the split drills both halves'
           loops and heartbeats stopped for 0.4-1.2 s before the heal (and a healthy robot was held
           dead, or the monitor ended the mission). 4 MiB holds the queues of 19 unreachable peers;
           Linux caps it at net.core.wmem_max, which dodge-agent names in its log when it is
           smaller (README "The fleet on a network"). A non-blocking send drops instead of
           waiting, but drops to reachable peers as well: robots of the same half were then held
           dead. -->
      <transport_descriptor>
        <transport_id>dodge_udp_lan</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="dodge_lan_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>dodge_udp_lan</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- 10 s instead of Fast DDS's 20 s frees a vanished robot's discovery state
                 sooner, yet leaves three 3 s announcements per lease for Wi-Fi drops. Robot
                 failure itself is detected from the heartbeats topic, not from this lease. -->
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>3</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- qos:begin (keep identical in loopback.xml and lan.xml)

         dodge_log_*: an append-only log every replica must see in full, late joiners included
         (rt/dodge/choices, rt/dodge/digests). A 49x49 mission has ~2400 cells and up to ~5000
         choices counting lazy ones; 20000 leaves room for re-planning epochs. KEEP_ALL drops
         silently beyond max_samples, so the limit is explicit and resource limits agree with
         it (one instance: the topics have no key). The log is replayed to late joiners only
         while its writer lives. The writer's heartbeat lets a reader notice a lost sample; every 5 ms,
         with the reader answering a heartbeat and the writer a NACK at once (no response
         delay), a lost choice is repaired in about 5 ms: with 10% packet loss a 361-turn plan
         took 17.3 s at 100 ms, 7.4 s at 20 ms and 4.2-7.0 s at 10 ms (the longest "planned
         in"); with the joining hold, the shortest took 2.3-3.6 s at 10 ms and 1.9-3.5 s
         (median 2.1 s) at 5 ms, against 1.4-1.6 s without loss (README "The fleet on a
         network"). Fast DDS sends periodic
         heartbeats only while a reader has not acknowledged everything.
         Data sharing is off on every endpoint: it is shared memory too. -->
    <data_writer profile_name="dodge_log_writer">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>20000</max_samples_per_instance>
          <allocated_samples>1000</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
        <nackResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="dodge_log_reader">
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>20000</max_samples_per_instance>
          <allocated_samples>1000</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>0</nanosec>
        </heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- dodge_latest_*: state where only each writer's newest sample matters, delivered
         reliably and replayed to late joiners (rt/dodge/plans, rt/dodge/progress,
         rt/dodge/coverage). The topics have no key (ROS 2 messages cannot have one), so all
         robots share one instance: the reader keeps 64 samples (more than the 62 robot ids
         a map can name) so that one robot's update never pushes out another's before it is
         taken. -->
    <data_writer profile_name="dodge_latest_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="dodge_latest_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- dodge_heartbeat_*: liveness (rt/dodge/heartbeats). A lost heartbeat is replaced by the
         next one, so best effort and volatile; the writer keeps only its newest. The reader
         keeps 64 for the same reason as dodge_latest_reader: one keyless topic for all robots. -->
    <data_writer profile_name="dodge_heartbeat_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="dodge_heartbeat_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- qos:end -->
  </profiles>
</dds>
