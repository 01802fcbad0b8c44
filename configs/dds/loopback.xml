<?xml version="1.0" encoding="UTF-8"?>
<!--
  configs/dds/loopback.xml: dodge's default Fast DDS 2.9 profile. Everything stays on this
  host: the only transport is UDPv4 bound to 127.0.0.1; discovery is unicast to 127.0.0.1 only
  (no multicast locators at all, so nothing leaves through the machine's real interfaces).
  Every test and launch script uses this file.

  No shared memory (no SHM transport, data sharing off): in Fast DDS 2.9 a process killed with
  SIGKILL while it holds a shared-memory lock makes its peers abort ("Interprocess mutex timeout
  ... owner died", or PDP.cpp's liveliness assertion), and killed robots are what dodge is built
  to survive. README "DDS profiles" has the drill that measures it.

  Fast DDS 2.9 reads it only through the environment variable
    FASTRTPS_DEFAULT_PROFILES_FILE=/path/to/configs/dds/loopback.xml
  (FASTDDS_DEFAULT_PROFILES_FILE is ignored by 2.9), and the participant profile applies only
  to participants created with the default QoS (PARTICIPANT_QOS_DEFAULT), hence
  is_default_profile="true". The data_writer / data_reader profiles are loaded by name
  (dodge::msg topic table in idl/include/dodge/msg/topics.hpp).

  The QoS block between "qos:begin" and "qos:end" must stay identical to the one in lan.xml
  (tests/system/dds_smoke_test.cpp checks it).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- maxInitialPeersRange: discovery probes participant ids 0..31 on 127.0.0.1; it must be
           at least the number of DDS participants on one host (daemons, monitor, tools). -->
      <transport_descriptor>
        <transport_id>dodge_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="dodge_loopback_participant" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>dodge_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A participant that vanishes (SIGKILL, crash) is forgotten after 3 s instead of
                 Fast DDS's 20 s, so a restarted robot is not shadowed by its dead self and
                 tests that kill processes finish quickly; announcing every 1 s keeps three
                 chances per lease on a busy host. Robot failure itself is detected from the
                 heartbeats topic, not from this lease. -->
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <!-- Setting a metatraffic unicast list (and no multicast list) is what keeps Fast DDS
               from adding its default discovery multicast locator 239.255.0.1. The port is
               left out: Fast DDS derives it from the domain id and participant id. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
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
