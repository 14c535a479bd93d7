<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- homeokinesis-dds participant profile "secure": DDS Security on UDPv4 whitelisted to 127.0.0.1
     (no shared memory: data-sharing cannot be combined with security, and on UDP every byte can be
     checked with a capture). Plugins: PKI-DH authentication, Access-Permissions access control,
     AES-GCM-GMAC encryption. The files come from deploy/security/make-security.sh: the daemons fill
     in the file:// URIs below from $HK_SECURITY_DIR (default /etc/homeokinesis-dds/security) and
     their identity (plant, controller, monitor; hk-param is operator; $HK_IDENTITY overrides):
       identity_ca, permissions_ca  DIR/ca.pem
       identity_certificate         DIR/IDENTITY/cert.pem
       private_key                  DIR/IDENTITY/key.pem
       governance, permissions      DIR/governance.p7s, DIR/permissions.p7s
     A property given here explicitly is kept as it is. Discovery as in the udp profile, lease 3 s. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hk_secure_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- 4 MiB socket buffers (the kernel caps them at net.core.rmem_max / wmem_max): with the
             default 208 KiB, a secure lockstep run on 2 cores lost up to 10 % of its frames to
             receive-buffer overflows (RcvbufErrors in /proc/net/snmp) while tcpdump ran. -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="secure">
      <rtps>
        <userTransports>
          <transport_id>hk_secure_udp_loopback</transport_id>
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
        <propertiesPolicy>
          <properties>
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
