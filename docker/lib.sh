# Shared by docker/smoke.sh and docker/compose-smoke.sh (sourced, not run): step
# timing, a Docker daemon started where none runs, and a base image where no
# registry answers. The caller sets WORK (a scratch directory) before sourcing.

LOCAL_BASE=local/python:3.11-bookworm
MIRROR=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
DOCKERD_PID=""
T0=$EPOCHREALTIME
LAST=$T0

step() {  # step NAME: time since the previous step and since the start
    local now=$EPOCHREALTIME
    python3 -c "import sys; a,b,c=map(float,sys.argv[1:4]); print(f'{sys.argv[4]:<48} {b-a:7.1f} s  (total {b-c:6.1f} s)')" \
        "$LAST" "$now" "$T0" "$1"
    LAST=$now
}

start_dockerd() {  # start_dockerd ARGS...: a daemon of our own (root) unless one answers
    docker info >/dev/null 2>&1 && return 0
    echo "no Docker daemon: starting dockerd $*"
    dockerd "$@" >"$WORK/dockerd.log" 2>&1 &
    DOCKERD_PID=$!
    for _ in $(seq 120); do docker info >/dev/null 2>&1 && break; sleep 0.5; done
    docker info >/dev/null 2>&1 || { echo "dockerd did not start"; cat "$WORK/dockerd.log"; exit 1; }
    step "start dockerd"
}

stop_dockerd() {  # stop the daemon start_dockerd started, by its PID
    [ -n "$DOCKERD_PID" ] || return 0
    kill "$DOCKERD_PID" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$DOCKERD_PID" 2>/dev/null || break; sleep 0.2; done
    DOCKERD_PID=""
}

pick_base() {  # sets BASE: python:3.11-slim if it can be pulled, else $LOCAL_BASE (made once)
    [ -z "${BASE:-}" ] || return 0
    if timeout 60 docker pull -q python:3.11-slim >/dev/null 2>&1; then
        BASE=python:3.11-slim
        step "pull python:3.11-slim"
        return 0
    fi
    BASE=$LOCAL_BASE
    docker image inspect "$BASE" >/dev/null 2>&1 && return 0
    echo "no registry: making $BASE with debootstrap"
    local rootfs=$WORK/rootfs
    debootstrap --variant=minbase --include=python3,python3-venv,ca-certificates \
        bookworm "$rootfs" "$MIRROR" >"$WORK/debootstrap.log" 2>&1 \
        || { tail -20 "$WORK/debootstrap.log"; exit 1; }
    # pip in the image must trust the same CAs as this machine (local ones too);
    # they stay in the image made here and are never committed.
    cp /usr/local/share/ca-certificates/*.crt "$rootfs/usr/local/share/ca-certificates/" \
        2>/dev/null || true
    chroot "$rootfs" update-ca-certificates >/dev/null
    chroot "$rootfs" python3 -m venv /opt/venv
    tar -C "$rootfs" -c . | docker import \
        --change 'ENV PATH=/opt/venv/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
        --change 'ENV LANG=C.UTF-8' - "$BASE" >/dev/null
    rm -rf "$rootfs"
    step "debootstrap and import $BASE"
}
