"""The GET routes (examples, health); the POST routes are made from the endpoint table
(:mod:`service.routing`)."""
