# A stand-in for postgres:16 where no registry can be reached (docker/compose-smoke.sh):
# Debian's PostgreSQL (bookworm: 15) on a local base, with the official image's
# POSTGRES_USER, POSTGRES_PASSWORD, POSTGRES_DB, its data directory and pg_isready.
#   docker build --build-arg BASE=local/python:3.11-bookworm -t local/postgres:15 docker/postgres
ARG BASE=debian:bookworm-slim
FROM ${BASE}
# no cluster from the package's post-install: the entrypoint makes one in PGDATA
RUN mkdir -p /etc/postgresql-common \
    && echo "create_main_cluster = false" > /etc/postgresql-common/createcluster.conf \
    && apt-get update && apt-get install -y --no-install-recommends postgresql \
    && rm -rf /var/lib/apt/lists/* \
    && mkdir -p /var/lib/postgresql/data /run/postgresql \
    && chown postgres:postgres /var/lib/postgresql/data /run/postgresql
ENV PATH=/usr/lib/postgresql/15/bin:$PATH PGDATA=/var/lib/postgresql/data
COPY entrypoint.sh /usr/local/bin/
USER postgres
VOLUME ["/var/lib/postgresql/data"]
EXPOSE 5432
ENTRYPOINT ["/bin/sh", "/usr/local/bin/entrypoint.sh"]
