# openapi-python-client configuration for clients/generated/python (see clients/generate.py)
project_name_override: formation-designer-client
package_name_override: formation_designer_client
# no formatter: the committed output then depends only on the document and the generator
post_hooks: []
