"""Service settings: limits and tuning, read from ``FORMATION_*`` environment variables.

Every field can be set in the environment with the prefix ``FORMATION_`` and
the field name in upper case, e.g. ``FORMATION_MAX_DENSE_AGENTS=1000`` or
``FORMATION_MAX_BODY_BYTES=67108864``.  The application is built by
``service.main.create_app(settings)``; tests pass their own ``Settings`` or
override the ``get_settings`` dependency.
"""

from __future__ import annotations

import re
from typing import Annotated

from fastapi import Depends, Request
from pydantic import Field, SecretStr, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

__all__ = ["Settings", "get_settings", "SettingsDep", "ENV_PREFIX", "split_keys"]

ENV_PREFIX = "FORMATION_"


class Settings(BaseSettings):
    """Limits of the service (environment variables ``FORMATION_<NAME>``)."""

    # errors never show the input: it may be a key
    model_config = SettingsConfigDict(
        env_prefix=ENV_PREFIX, frozen=True, extra="ignore", hide_input_in_errors=True
    )

    max_dense_agents: int = Field(
        2000,
        ge=1,
        description="Most agents for work on dense n×n matrices (assign, custom eigenstructures, "
        "repair, dense output). Env FORMATION_MAX_DENSE_AGENTS.",
    )
    max_structured_agents: int = Field(
        2_000_000,
        ge=1,
        description="Most agents for structured O(n) designs (star, cycle, line, tree, "
        "hierarchical) answered sparse. Env FORMATION_MAX_STRUCTURED_AGENTS.",
    )
    max_samples: int = Field(
        10_000,
        ge=2,
        description="Most time samples of a simulated trajectory. Env FORMATION_MAX_SAMPLES.",
    )
    max_trajectory_values: int = Field(
        5_000_000,
        ge=1,
        description="Most complex values (samples × agents) in one trajectory. "
        "Env FORMATION_MAX_TRAJECTORY_VALUES.",
    )
    max_simulation_work: float = Field(
        2e9,
        gt=0,
        description="Most estimated work of one simulation by expm_multiply (sparse and "
        "hierarchical designs), in multiply-adds: the matrix-vector products it takes, which "
        "grow like ‖M‖₁·t_final, times nnz(M) + n + 1000 (designer.simulate's max_work, "
        "checked before integrating; above it the request gets 422 invalid_input at once). "
        "The default is a few seconds of work on one core. "
        "Env FORMATION_MAX_SIMULATION_WORK.",
    )
    max_render_agents: int = Field(
        300,
        ge=1,
        description="Most agents drawn by `render: svg`. Env FORMATION_MAX_RENDER_AGENTS.",
    )
    max_body_bytes: int = Field(
        256 * 2**20,
        ge=1024,
        description="Largest request body in bytes; larger bodies get 413 before they are read "
        "(the default admits a dense JSON request at the dense agent limit). "
        "Env FORMATION_MAX_BODY_BYTES.",
    )
    max_convex_agents: int = Field(
        40,
        ge=1,
        description="Most agents for the convex models with n² unknowns or dense n²×n maps: "
        "repair method 'convex', topology design, and the eigenvalue choice with objective "
        "'sparsity' or gain_norm 'max'. The solver's time limit bounds its iterations, not "
        "the model's set-up, which grows fast with n (about 20 s at n = 40 and 2 minutes at "
        "n = 60 on a loaded 2-core machine). Env FORMATION_MAX_CONVEX_AGENTS.",
    )
    max_sparse_convex_agents: int = Field(
        20_000,
        ge=1,
        description="Most agents for the sparse convex models (certificate sparse_gershgorin, "
        "or auto with scalar agents above 30): O(edges + n), about 10 s at n = 10⁴ with mean "
        "degree 6 (docs/convex.md). Env FORMATION_MAX_SPARSE_CONVEX_AGENTS.",
    )
    max_eigenvalue_agents: int = Field(
        200,
        ge=1,
        description="Most agents for the eigenvalue choice with objective 'margin' or 'gain' "
        "and gain_norm 'fro' (an LP/SOCP with n unknowns). Its set-up, O(n³ + |zero_edges|·n²), "
        "is not bounded by the solver's time limit: 2–9 s at n = 200, 36 s at n = 800 on a "
        "loaded 2-core machine. Env FORMATION_MAX_EIGENVALUE_AGENTS.",
    )
    convex_time_limit: float = Field(
        30.0,
        gt=0,
        description="Time limit in seconds for one convex solve (repair method 'convex', "
        "eigenvalue choice, topology design). Env FORMATION_CONVEX_TIME_LIMIT.",
    )
    process_decode_bytes: int = Field(
        4 * 2**20,
        ge=0,
        description="Bodies larger than this are parsed in a separate decoder process, so that "
        "JSON parsing (which holds the interpreter lock) never stalls other requests. "
        "0 parses every body in a worker thread. Env FORMATION_PROCESS_DECODE_BYTES.",
    )
    decode_workers: int = Field(
        1,
        ge=1,
        description="Decoder processes for large bodies. Env FORMATION_DECODE_WORKERS.",
    )
    blas_threads: int = Field(
        1,
        ge=0,
        description="BLAS/LAPACK threads per service process (0: the library's default). One "
        "suits several workers on a few cores: multithreaded OpenBLAS made the 4×4 solves of "
        "small designs a hundred times slower there. Env FORMATION_BLAS_THREADS.",
    )
    # connections (service.connections: uvicorn's protocol with read deadlines and caps)
    header_timeout: float = Field(
        10.0,
        gt=0,
        description="Seconds a connection may take to send its request line and headers (from "
        "the connection's opening, and from the first byte of each later request); then 408 "
        "and the connection is closed. Env FORMATION_HEADER_TIMEOUT.",
    )
    body_timeout: float = Field(
        20.0,
        gt=0,
        description="Seconds a request body may take to arrive after its headers; then 408 and "
        "the connection is closed. Env FORMATION_BODY_TIMEOUT.",
    )
    keep_alive_timeout: float = Field(
        5.0,
        gt=0,
        description="Seconds an idle keep-alive connection is kept open between requests. "
        "Env FORMATION_KEEP_ALIVE_TIMEOUT.",
    )
    max_connections: int = Field(
        1000,
        ge=1,
        description="Open connections (or requests in progress) per process beyond which a "
        "request is answered 503 (uvicorn's limit_concurrency). Env FORMATION_MAX_CONNECTIONS.",
    )
    large_body_bytes: int = Field(
        2**20,
        ge=0,
        description="A body declared larger than this (or sent chunked) counts as large. "
        "Env FORMATION_LARGE_BODY_BYTES.",
    )
    max_large_bodies: int = Field(
        4,
        ge=1,
        description="Requests with a large body served at a time per process; another is "
        "answered 503 with Retry-After before its body is read. Env FORMATION_MAX_LARGE_BODIES.",
    )
    # jobs (service.jobs, docs/jobs.md)
    data_dir: str = Field(
        "formation-data",
        description="Folder of the service's files: the SQLite job store `jobs.sqlite3` "
        "(created on first use). Env FORMATION_DATA_DIR.",
    )
    database_url: str | None = Field(
        None,
        description="Where jobs are stored: unset for SQLite under FORMATION_DATA_DIR, "
        "`sqlite:///<path>` for another SQLite file, `postgresql://user@host/db` for Postgres "
        "(needs psycopg: the `postgres` extra). Env FORMATION_DATABASE_URL.",
    )
    job_workers: int = Field(
        1,
        ge=1,
        description="Jobs run at once by each server process, each in a fresh worker process "
        "that ends with its job. Env FORMATION_JOB_WORKERS.",
    )
    job_warm_worker: bool = Field(
        True,
        description="Keep one worker process started ahead, its imports done (a few seconds), "
        "so that a job starts at once; it takes the next job and ends with it. "
        "Env FORMATION_JOB_WARM_WORKER.",
    )
    job_time_limit: float = Field(
        3600.0,
        gt=0,
        description="Seconds a job may run before its worker is stopped (failed, "
        "job_time_limit). Env FORMATION_JOB_TIME_LIMIT.",
    )
    job_ttl: float = Field(
        7 * 24 * 3600.0,
        gt=0,
        description="Seconds a finished job and its answer are kept. Env FORMATION_JOB_TTL.",
    )
    job_stale_after: float = Field(
        20.0,
        gt=0,
        description="A running job whose server has not beaten for this many seconds (killed "
        "or crashed) is re-queued, or failed after FORMATION_JOB_MAX_ATTEMPTS. "
        "Env FORMATION_JOB_STALE_AFTER.",
    )
    job_max_attempts: int = Field(
        2,
        ge=1,
        description="Attempts of a job whose server died under it before it is failed. "
        "Env FORMATION_JOB_MAX_ATTEMPTS.",
    )
    worker_agents: int | None = Field(
        None,
        ge=1,
        description="Synchronous requests designing at least this many agents are answered in "
        "a job worker process (the answer is the same; the server's memory stays where it "
        "was; the answer carries Formation-Job). Unset: every synchronous request is answered "
        "in the server. Env FORMATION_WORKER_AGENTS.",
    )
    dask_address: str | None = Field(
        None,
        description="Address of an existing Dask scheduler (`tcp://host:8786`) on which studies "
        "run their tasks; unset, a study runs on a process pool in its job's worker (in the "
        "request's thread when synchronous). Env FORMATION_DASK_ADDRESS.",
    )
    max_study_sets: int = Field(
        200_000,
        ge=1,
        description="Most failure sets of one link-failure study (all of them, or a sample). "
        "Env FORMATION_MAX_STUDY_SETS.",
    )
    # access control (service.security)
    api_keys: SecretStr | None = Field(
        None,
        description="API keys separated by commas or whitespace, each of printable ASCII "
        "characters. When set, every endpoint except /health (and the documentation pages "
        "/docs, /redoc, their assets and /openapi.json) needs `Authorization: Bearer <key>` "
        "(401 without one, 403 with a wrong one); unset, no key is needed. A value that "
        "holds no key (empty, or only commas and spaces) is refused at start-up, never read "
        "as 'no keys'. Env FORMATION_API_KEYS.",
    )
    cors_origins: str = Field(
        "",
        description="Origins allowed to call the service from a browser, separated by commas "
        "(`*` for any). Empty (the default) sends no CORS headers, so browsers refuse "
        "cross-origin calls. Env FORMATION_CORS_ORIGINS.",
    )

    @field_validator("api_keys")
    @classmethod
    def _keys_are_tokens(cls, value: SecretStr | None) -> SecretStr | None:
        if value is not None:
            split_keys(value.get_secret_value())  # raises ValueError; the value is never shown
        return value


def split_keys(text: str) -> list[str]:
    """The API keys of a ``FORMATION_API_KEYS`` value: separated by commas or ASCII whitespace.

    Raises ``ValueError`` when the value holds no key, or when a key has a
    character that is not printable ASCII (such a key could never match: the
    ``Authorization`` header is read as latin-1).  The message names the
    key's position, never the key.
    """
    keys = [k for k in _KEY_SEPARATORS.split(text) if k]
    if not keys:
        raise ValueError(
            "FORMATION_API_KEYS is set but holds no key (empty, or only commas and spaces); "
            "give at least one key, or unset it to run without keys."
        )
    for position, key in enumerate(keys, start=1):
        bad = next((i for i, ch in enumerate(key) if not "!" <= ch <= "~"), None)
        if bad is not None:
            raise ValueError(
                f"FORMATION_API_KEYS: key {position} of {len(keys)} has a character that is "
                f"not printable ASCII at position {bad + 1}; keys are tokens of the "
                "characters ! to ~ (letters, digits, punctuation), separated by commas or "
                "spaces."
            )
    return keys


#: commas and ASCII whitespace separate keys (not other Unicode spaces: those are refused)
_KEY_SEPARATORS = re.compile(r"[,\s]+", re.ASCII)


async def get_settings(request: Request) -> Settings:
    """The settings the running application was built with (a FastAPI dependency).

    ``async``: FastAPI runs a plain ``def`` dependency in a worker thread, and
    each such hand-over costs more CPU than an n = 5 design's validation.
    """
    return request.app.state.settings  # type: ignore[no-any-return]


SettingsDep = Annotated[Settings, Depends(get_settings)]
