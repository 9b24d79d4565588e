# lanemap for region jobs (deploy/README.md): Debian 12, the dependencies through the project's own
# scripts/install-deps.sh, a Release build without the tests. Build from the repository root:
#   docker build -f deploy/Dockerfile -t lanemap:latest .
FROM debian:12

SHELL ["/bin/bash", "-o", "pipefail", "-c"]
WORKDIR /opt/lanemap
COPY . .
# install-deps.sh runs apt-get itself (update, install --no-install-recommends); the lists go afterwards.
RUN scripts/install-deps.sh \
    && BUILD_TYPE=Release scripts/build.sh -DBUILD_TESTING=OFF -DLANEMAP_CUDA=OFF \
    && rm -rf /var/lib/apt/lists/* build/CMakeFiles
ENV LANEMAP=/opt/lanemap/build/lanemap
ENV PATH=/opt/lanemap/build:$PATH
# A region job runs: deploy/regions.sh region DIR INDEX (INDEX from the job engine).
ENTRYPOINT ["/opt/lanemap/deploy/regions.sh"]
CMD ["--help"]
