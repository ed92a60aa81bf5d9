# The two secrets eelab needs, as an example to copy (never commit real values):
#   kubectl create secret generic eelab-db --from-literal=password="$(openssl rand -hex 24)" \
#     --from-literal=url="postgresql://eelab@eelab-postgres:5432/eelab"
#   kubectl create secret generic eelab-token --from-literal=token="$(openssl rand -hex 24)"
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
