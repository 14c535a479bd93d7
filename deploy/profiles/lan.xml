<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- homeokinesis-dds participant profile "lan": for daemons on different hosts of one network with
     multicast. UDPv4 on every interface of the host, discovery by multicast (239.255.0.1, the DDS
     standard ports of the domain), no shared memory, no built-in transports. OPT-IN ONLY: this profile
     sends discovery out of every interface, so use it only on a network meant for the robots (or
     inside network namespaces, as tests/integration/multihost_test.sh does). To keep it to one
     interface, add an <interfaceWhiteList> with that interface's address.
     Short lease: a peer that is cut off is noticed within 3 s. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hk_lan_udp</transport_id>
        <type>UDPv4</type>
        <!-- 4 MiB socket buffers (capped by net.core.rmem_max / wmem_max; see secure.xml) -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="lan">
      <rtps>
        <userTransports>
          <transport_id>hk_lan_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
