# The three secrets eelab needs, as an example to copy (never commit real values):
#   kubectl create secret generic eelab-db --from-literal=password="$(openssl rand -hex 24)" \
#     --from-literal=url="postgresql://eelab@eelab-postgres:5432/eelab"
#   kubectl create secret generic eelab-token --from-literal=token="$(openssl rand -hex 24)"
#   kubectl create secret tls eelab-tls --cert=eelab-cert.pem --key=eelab-key.pem
# (the certificate for the names clients use, e.g. eelab and eelab.lab.example: the lab's CA, or
# README's `openssl req -x509` line with -addext "subjectAltName=DNS:eelab,DNS:eelab.lab.example").
# The URL names no password; the containers get it as PGPASSWORD (libpq reads it). For an external
# database put its URL in `url` (and its password in `password`).
apiVersion: v1
kind: Secret
metadata:
  name: eelab-db
type: Opaque
stringData:
  url: postgresql://eelab@eelab-postgres:5432/eelab
  password: change-me
---
apiVersion: v1
kind: Secret
metadata:
  name: eelab-token
type: Opaque
stringData:
  token: change-me
---
apiVersion: v1
kind: Secret
metadata:
  name: eelab-tls
type: kubernetes.io/tls
stringData:
  tls.crt: change-me
  tls.key: change-me
