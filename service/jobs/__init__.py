"""Jobs that outlive a request: a durable store, worker processes, progress (docs/jobs.md)."""
