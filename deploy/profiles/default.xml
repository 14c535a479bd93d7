<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- homeokinesis-dds participant profile "default": shared memory plus UDPv4 on the loopback
     interface only (whitelist 127.0.0.1); no built-in transports, so nothing leaves this machine.
     Short lease: a dead peer is noticed within 3 s (Fast DDS's default is 20 s). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hk_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hk_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- Discovery is unicast to the initial peer: announce to the ports of participant ids
             0-63, not Fast DDS's default 0-3, so that dozens of daemons on one host all meet. -->
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="default">
      <rtps>
        <userTransports>
          <transport_id>hk_shm</transport_id>
          <transport_id>hk_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
