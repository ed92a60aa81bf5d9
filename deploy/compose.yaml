# One machine, the lab set-up (issue 15): PostgreSQL, one eelab front end (REST, dashboard,
# streams; --workers 0) and N eelab workers claiming runs and sweep points from the database.
#   printf '%s' "$(openssl rand -hex 24)" > deploy/secrets/db-password
#   printf '%s' "$(openssl rand -hex 24)" > deploy/secrets/eelab-token
#   docker compose -p eelab -f deploy/compose.yaml up --build --scale worker=4
# The dashboard is then on http://127.0.0.1:8080 (published on loopback only: put TLS in front,
# deploy/nginx/eelab.conf, before opening it to a lab network, or give the server --tls-cert and
# --tls-key from two more secrets, README "Serving beyond loopback"). The server binds 0.0.0.0
# inside its container with a token and no TLS, which it refuses without --insecure: here the
# clear text stays on this machine (the port is published on 127.0.0.1 only). The image is
# docker/Dockerfile.
# Linted by tests/deploy/manifests.test.mjs against the Compose Specification's JSON schema.

services:
  postgres:
    image: postgres:15
    environment:
      POSTGRES_USER: eelab
      POSTGRES_DB: eelab
      POSTGRES_PASSWORD_FILE: /run/secrets/db-password
    secrets: [db-password]
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "eelab", "-d", "eelab"]
      interval: 5s
      timeout: 3s
      retries: 20
    restart: unless-stopped

  server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: eelab:latest
    # The URL names no password: libpq takes it from PGPASSWORD, which the entrypoint reads from
    # the secret file (so it is in no file of the project and in no `docker inspect`).
    environment:
      EELAB_DB: postgresql://eelab@postgres:5432/eelab
    entrypoint: ["/bin/sh", "-c", "PGPASSWORD=$$(cat /run/secrets/db-password) exec /usr/local/bin/eelab \"$$@\"", "eelab"]
    depends_on:
      postgres:
        condition: service_healthy
    restart: unless-stopped
    secrets: [db-password, eelab-token]
    command: [serve, --host, 0.0.0.0, --port, "8080", --workers, "0", --web-root, /usr/local/share/eelab/web,
              --auth-token-file, /run/secrets/eelab-token, --allowed-hosts, localhost, --insecure]
    ports:
      - "127.0.0.1:8080:8080"
    healthcheck:  # the runtime image has no curl: bash's /dev/tcp
      test: ["CMD", "bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/8080 && printf 'GET /api/v1/health HTTP/1.1\\r\\nHost: 127.0.0.1\\r\\nConnection: close\\r\\n\\r\\n' >&3 && head -1 <&3 | grep -q ' 200 '"]
      interval: 10s
      timeout: 3s
      retries: 5

  worker:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: eelab:latest
    # The URL names no password: libpq takes it from PGPASSWORD, which the entrypoint reads from
    # the secret file (so it is in no file of the project and in no `docker inspect`).
    environment:
      EELAB_DB: postgresql://eelab@postgres:5432/eelab
    entrypoint: ["/bin/sh", "-c", "PGPASSWORD=$$(cat /run/secrets/db-password) exec /usr/local/bin/eelab \"$$@\"", "eelab"]
    depends_on:
      postgres:
        condition: service_healthy
    restart: unless-stopped
    secrets: [db-password]
    command: [worker, --jobs, "2"]
    deploy:
      replicas: 2

secrets:
  db-password:
    file: ./secrets/db-password
  eelab-token:
    file: ./secrets/eelab-token

volumes:
  pgdata:
