# One image for both roles, built with the project's own install script so
# the container and a bare Debian 12 host get the same packages.
#   docker build -f docker/Dockerfile -t strider .
# The server and client are separate targets of the compose file; a build on
# one image means every client runs a bit-identical simulator build, which the
# server's cross-client verification relies on.
FROM debian:12 AS build
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN bash /src/scripts/install-deps.sh
COPY . /src
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DSTRIDER_TESTS=OFF -DSTRIDER_BENCH=OFF \
 && cmake --build /build -j"$(nproc)" \
 && cmake --install /build --prefix /opt/strider

FROM debian:12
RUN apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      libode8 libpugixml1v5 libsqlite3-0 libssl3 ca-certificates \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/strider /opt/strider
ENV PATH=/opt/strider/bin:$PATH
# Models are installed to /opt/strider/share/strider/models.
# Unprivileged: neither role needs root.
RUN useradd --system --home /var/lib/strider --create-home strider
USER strider
WORKDIR /var/lib/strider
