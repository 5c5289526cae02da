# flexloads service image: `flexloads serve` (API + local workers) or `flexloads worker`.
FROM rust:1.95-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked --bin flexloads

FROM debian:bookworm-slim
RUN apt-get update && apt-get install -y --no-install-recommends ca-certificates \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/target/release/flexloads /usr/local/bin/flexloads
COPY examples /opt/flexloads/examples
WORKDIR /var/lib/flexloads
ENTRYPOINT ["flexloads"]
CMD ["serve"]
