"""One ``APIRouter`` per resource; each route validates, translates, calls the designer once."""
