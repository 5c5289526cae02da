# PostgreSQL, the API and a scalable pool of workers sharing one queue (DESIGN §9).
#   docker compose run --rm api keys create --tenant design-office   # once: prints an API key
#   docker compose up -d --scale worker=4                            # API on 127.0.0.1:8080
# The variables are the ones the README documents for `flexloads serve` and `flexloads worker`.
services:
  postgres:
    image: postgres:15
    environment:
      POSTGRES_USER: postgres
      POSTGRES_HOST_AUTH_METHOD: trust
      POSTGRES_DB: flexloads
    ports:
      - "127.0.0.1:5432:5432"
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "postgres"]
      interval: 2s
      retries: 30

  api:
    build: .
    command: ["serve"]
    environment:
      DATABASE_URL: postgres://postgres@postgres:5432/flexloads
      # Not loopback inside the container: API keys are required (`flexloads keys create`).
      FLEXLOADS_BIND: 0.0.0.0:8080
      # The API process computes too; set 0 to leave all computing to the workers.
      FLEXLOADS_WORKERS: "0"
      FLEXLOADS_LEASE_SECONDS: "30"
      RUST_LOG: info
    ports:
      - "127.0.0.1:8080:8080"
    depends_on:
      postgres:
        condition: service_healthy

  worker:
    build: .
    command: ["worker"]
    environment:
      DATABASE_URL: postgres://postgres@postgres:5432/flexloads
      # Compute threads per worker container (default: its cores).
      # FLEXLOADS_WORKERS: "2"
      FLEXLOADS_LEASE_SECONDS: "30"
      RUST_LOG: info
    depends_on:
      postgres:
        condition: service_healthy
    deploy:
      replicas: 2

volumes:
  pgdata:
