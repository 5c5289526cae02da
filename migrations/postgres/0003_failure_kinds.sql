-- flexloads result store, PostgreSQL dialect. Failure kinds: error_kind beside the stated reason
-- of a failed run (see src/store/failure_kind.rs for the words).
ALTER TABLE runs ADD COLUMN error_kind TEXT;

-- Runs failed before the column existed: the kind their reason's words state, else unclassified.
UPDATE runs SET error_kind = CASE
    WHEN error LIKE 'abandoned:%' THEN 'worker_lost'
    WHEN error LIKE 'internal error:%' OR error LIKE 'the result could not be encoded:%' THEN 'internal'
    WHEN error LIKE 'model document % is missing' OR error LIKE 'loading the model:%' THEN 'store'
    WHEN error LIKE 'model:%' OR error LIKE 'aeroelastic model:%' OR error LIKE 'gust:%'
        OR error LIKE 'unreadable run specification:%' OR error LIKE '$.trim.pitch_control:%'
        OR error LIKE '%has no pitch trim variable%' OR error LIKE '%pitch trim variable % asked for%'
        OR error LIKE '%no monitoring stations%' OR error LIKE '%invalid run options:%' THEN 'invalid_input'
    WHEN error LIKE '%unstable at this flight point%' THEN 'unstable'
    WHEN error LIKE '%of attached flow the strip theory%' OR error LIKE '%beyond the attached flow%'
        THEN 'beyond_validity'
    WHEN error LIKE '%no trimmed equilibrium beyond%' OR error LIKE '%(NotFinite)%'
        OR error LIKE '%strip aerodynamics%' THEN 'diverged'
    WHEN error LIKE '%did not converge%' OR error LIKE '%did not settle%' OR error LIKE '%(MaxIterations)%'
        OR error LIKE '%(SingularTangent)%' OR error LIKE '%is singular%' THEN 'not_converged'
    ELSE 'unclassified'
END
WHERE status = 'failed';
