//! The schema migrations of `migrations/`, embedded in the binary and applied with sqlx's
//! migrator (applied versions are recorded in `_sqlx_migrations`).

use std::borrow::Cow;

use sqlx::migrate::{Migration, MigrationType, Migrator};

use super::{Backend, Store, StoreError};

/// (version, description, SQLite text, PostgreSQL text) of every migration, in order.
const MIGRATIONS: &[(i64, &str, &str, &str)] = &[
    (
        1,
        "initial",
        include_str!("../../migrations/sqlite/0001_initial.sql"),
        include_str!("../../migrations/postgres/0001_initial.sql"),
    ),
    (
        2,
        "lost leases",
        include_str!("../../migrations/sqlite/0002_lost_leases.sql"),
        include_str!("../../migrations/postgres/0002_lost_leases.sql"),
    ),
    (
        3,
        "failure kinds",
        include_str!("../../migrations/sqlite/0003_failure_kinds.sql"),
        include_str!("../../migrations/postgres/0003_failure_kinds.sql"),
    ),
];

fn migrator(backend: Backend) -> Migrator {
    let migrations = MIGRATIONS
        .iter()
        .map(|&(version, description, sqlite, postgres)| {
            let sql = match backend {
                Backend::Sqlite => sqlite,
                Backend::Postgres => postgres,
            };
            Migration::new(
                version,
                Cow::Borrowed(description),
                MigrationType::Simple,
                Cow::Borrowed(sql),
                false,
            )
        })
        .collect::<Vec<_>>();
    Migrator {
        migrations: Cow::Owned(migrations),
        ..Migrator::DEFAULT
    }
}

/// Brings the database to the latest schema.
pub(super) async fn apply(store: &Store) -> Result<(), StoreError> {
    migrator(store.backend()).run(store.pool()).await?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dialects differ only where SQL does: the auto-increment key and the blob type.
    #[test]
    fn dialects_match_line_by_line() {
        for &(version, _, sqlite, postgres) in MIGRATIONS {
            let a: Vec<&str> = sqlite.lines().collect();
            let b: Vec<&str> = postgres.lines().collect();
            assert_eq!(a.len(), b.len(), "migration {version}");
            for (x, y) in a.iter().zip(&b) {
                let same = x
                    .replace("INTEGER PRIMARY KEY AUTOINCREMENT", "BIGSERIAL PRIMARY KEY")
                    .replace("BLOB", "BYTEA")
                    .replace("SQLite dialect", "PostgreSQL dialect");
                assert_eq!(&same, y, "migration {version}");
            }
        }
    }
}
