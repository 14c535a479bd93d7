<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- homeokinesis-dds participant profile "discovery-server": for networks without multicast. Every
     participant is a discovery CLIENT of one Fast DDS discovery server and finds its peers only
     through it; user data still flows directly between the participants (UDPv4). Start the server
     with Debian's fastdds-tools:
         fastdds discovery -i 0 -l 127.0.0.1 -p 11811
     (server id 0 has the GUID prefix below). As shipped, the server and the transports are on
     127.0.0.1: copy this file, put the server's address in <address> and drop the whitelist to
     use it across hosts (opt-in, never a default). Short lease: a dead peer is noticed within 3 s.
     Note: with a discovery server the DDS domain id does not separate systems; the server does. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hk_ds_udp</transport_id>
        <type>UDPv4</type>
        <!-- 4 MiB socket buffers (capped by net.core.rmem_max / wmem_max; see secure.xml) -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="discovery-server">
      <rtps>
        <userTransports>
          <transport_id>hk_ds_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
