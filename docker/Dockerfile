# eelab: build and test on Debian 12, then a slim runtime image.
#   docker build -f docker/Dockerfile -t eelab .
#   docker run --rm eelab simulate --preset snake --pretty
# Both stages install their packages with scripts/install-deps.sh, as README and CI do.

FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN scripts/build.sh && ctest --test-dir build --output-on-failure -j2

FROM debian:bookworm-slim AS runtime
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN EELAB_DEPS=runtime /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
COPY --from=build /src/build/eelab /usr/local/bin/eelab
RUN useradd --system --create-home eelab
USER eelab
WORKDIR /home/eelab
ENTRYPOINT ["/usr/local/bin/eelab"]
CMD ["--help"]
