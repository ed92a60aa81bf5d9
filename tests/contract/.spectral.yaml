# Spectral ruleset for api/openapi.yaml: `npm run lint:openapi` (fails on errors).
# The built-in OpenAPI rules, plus the conventions of this API as errors.
extends: ["spectral:oas"]
rules:
  # The project has no public contact point; the repository is the contact.
  info-contact: off

  eelab-errors-are-problems:
    description: Every 4xx and 5xx response is an RFC 9457 problem document (application/problem+json, the Problem schema).
    severity: error
    given: "$.paths[*][*].responses[?(@property.match(/^[45][0-9][0-9]$/))]"
    then:
      - field: content
        function: schema
        functionOptions:
          schema:
            type: object
            required: ["application/problem+json"]
            additionalProperties: false
            properties:
              application/problem+json:
                type: object
                required: [schema]
                properties:
                  schema:
                    type: object
                    required: [required]
                    properties:
                      required: {type: array, contains: {const: status}}

  eelab-body-errors-listed:
    description: An operation with a request body lists 400 (malformed JSON), 413, 415 and 422.
    severity: error
    given: "$.paths[*][?(@.requestBody)].responses"
    then:
      function: schema
      functionOptions:
        schema: {type: object, required: ["400", "413", "415", "422"]}

  eelab-parameter-errors-listed:
    description: An operation with parameters lists 422 (invalid parameters, each named with its value and limit).
    severity: error
    given: "$.paths[*][?(@.parameters && @.parameters.length > 0)].responses"
    then:
      function: schema
      functionOptions:
        schema: {type: object, required: ["422"]}

  eelab-busy-has-retry-after:
    description: A 503 tells the client when to retry.
    severity: error
    given: "$.paths[*][*].responses['503']"
    then:
      field: headers.Retry-After
      function: truthy

  eelab-unauthorized-has-www-authenticate:
    description: A 401 names the scheme in WWW-Authenticate.
    severity: error
    given: "$.paths[*][*].responses['401']"
    then:
      field: headers.WWW-Authenticate
      function: truthy

  eelab-created-has-location:
    description: A 201 gives the Location of what it created.
    severity: error
    given: "$.paths[*][*].responses['201']"
    then:
      field: headers.Location
      function: truthy

  eelab-request-objects-closed:
    description: Request bodies refuse unknown fields (the server does).
    severity: error
    given: "$.paths[*][*].requestBody.content['application/json'].schema"
    then:
      field: additionalProperties
      function: falsy

# Expected warning: operation-success-response on GET /api/v1/runs/{id}/stream, a WebSocket
# endpoint whose success is 101 Switching Protocols (the rule wants a 2xx or 3xx).
