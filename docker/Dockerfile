# eelab: build and test on Debian 12, then a slim runtime image.
#   docker build -f docker/Dockerfile -t eelab .
#   docker run --rm eelab simulate --preset snake --pretty
# Both stages install their packages with scripts/install-deps.sh, as README and CI do.
# No Docker engine on the development and CI machines: this file has not been built there.
# scripts/fresh-machine-test.sh stands in for it (the same install-deps.sh in an empty
# debootstrapped bookworm root, then the README's commands), and scripts/check-deps.sh checks the
# lists against what a build used, the runtime list (EELAB_DEPS=runtime) against `ldd eelab`.
# See docker/README.md.

FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN EELAB_DEPS=native scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN scripts/build.sh && ctest --test-dir build -L unit --output-on-failure -j2

FROM debian:bookworm-slim AS runtime
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN EELAB_DEPS=runtime /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
# The binary with the programs of `eelab serve` and `eelab optimize` and its PostgreSQL module, all
# found in the binary's own directory (/proc/self/exe is the link's target, so the link in bin/
# finds them).
COPY --from=build /src/build/eelab /src/build/eelab-serve /src/build/eelab-optimize /src/build/eelab-postgres.so /usr/local/lib/eelab/
RUN ln -s /usr/local/lib/eelab/eelab /usr/local/bin/eelab
RUN useradd --system --create-home eelab
USER eelab
WORKDIR /home/eelab
COPY --from=build /src/web /usr/local/share/eelab/web
EXPOSE 8080
ENTRYPOINT ["/usr/local/bin/eelab"]
# In a container the server must listen beyond loopback: give it a token (or --insecure).
CMD ["serve", "--host", "0.0.0.0", "--port", "8080", "--db", "/home/eelab/eelab.db", "--web-root", "/usr/local/share/eelab/web", "--auth-token-file", "/run/secrets/eelab-token"]
