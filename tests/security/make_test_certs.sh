#!/usr/bin/env bash
# Makes throwaway, test-only TLS material in DIR with openssl (P-256 keys, valid for 2 days):
#
#   ca.crt ca.key             the test CA
#   server.crt server.key     signed by ca; SAN IP:127.0.0.1, IP:::1, DNS:localhost; serverAuth
#   client.crt client.key     signed by ca; clientAuth ("a good client certificate")
#   other-ca.crt other-ca.key a second, unrelated CA
#   other-client.crt .key     signed by other-ca ("a wrong client certificate")
#
#   tests/security/make_test_certs.sh "$(mktemp -d)"
#
# Run by the security tests (C++ and Python) at test time; nothing it makes is committed. Its
# own openssl config, so the machine's openssl.cnf cannot change the extensions.
set -euo pipefail
dir=${1:?usage: make_test_certs.sh DIR}
mkdir -p "$dir"
cd "$dir"
umask 077

cat > openssl.cnf <<'CNF'
[req]
distinguished_name = dn
prompt = no
[dn]
CN = unused
[ca]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[server]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature
extendedKeyUsage = serverAuth
subjectAltName = IP:127.0.0.1, IP:::1, DNS:localhost
authorityKeyIdentifier = keyid
[client]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature
extendedKeyUsage = clientAuth
authorityKeyIdentifier = keyid
CNF

key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }

ca() {  # NAME SUBJECT
  key "$1.key"
  openssl req -config openssl.cnf -new -x509 -key "$1.key" -out "$1.crt" -days 2 \
    -subj "$2" -extensions ca -set_serial "0x$(openssl rand -hex 8)"
}

leaf() {  # NAME CA SUBJECT EXTENSIONS
  key "$1.key"
  openssl req -config openssl.cnf -new -key "$1.key" -out "$1.csr" -subj "$3"
  openssl x509 -req -in "$1.csr" -CA "$2.crt" -CAkey "$2.key" -out "$1.crt" -days 2 \
    -extfile openssl.cnf -extensions "$4" -set_serial "0x$(openssl rand -hex 8)" 2>/dev/null
  rm -f "$1.csr"
}

ca ca "/CN=Orient test CA"
ca other-ca "/CN=Orient other test CA"
leaf server ca "/CN=localhost" server
leaf client ca "/CN=orient test client" client
leaf other-client other-ca "/CN=orient other test client" client
# The harness and the tests read them as the same user; certificates may be world-readable.
chmod 644 ./*.crt
