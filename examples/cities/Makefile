# The sample cities through every tool, each step a file (out/CITY/...).
#
# Forestry, per OpenStreetMap extract (highways, areas, buildings, trees):
#   lots.geojson, plants.geojson   street blocks as lots, planted by zone presets (ppm-place)
#   fitted.geojson                 lot parameters fitted to the city's real trees (coverage-infer fit)
#   fitted-plants.geojson          plants of the fitted lots (ppm-place)
#   stats.json                     point statistics of those plants against the real trees and
#                                  uniform points, per zone (coverage-infer stats --compare)
#   preset-stats.json              the same for the plants of the zone presets (plants.geojson);
#                                  both with street trees per 100 m and their spacing along the road
#   trees.glb                      the trees of grow_CITY (else GROW_ONLY) grown into a scene (grow-trees)
#   trees.validation.json          the Khronos glTF validator on it (skipped without Node.js)
# Parcels (Cambridge, MA; with ../shared only): plants.geojson of the parcels as lots.
# Shapes, per model: groups.json (gestalt-group), abstract.glb (abstract), lod.lod.json (lod-chain).
# Every step also writes STEP.time.json (wall and CPU seconds, peak memory) for scripts/regress.
#
#   make                            Berlin-Neukoelln and Ingolstadt 4018257 (bundled), and with
#                                   ../shared/data (or GF_SHARED_DATA) also Helsinki, Monaco,
#                                   London St George's, the Cambridge parcels and the Ingolstadt,
#                                   Rotterdam and Delft models
#   make CITIES=berlin MODELS=      only Berlin
#   make -j2                        the same bytes; a second make does nothing
#   make GROUP_FLAGS="--t-s 0.8"    extra gestalt-group flags (e.g. to see what a setting moves)
BIN      ?= ../../build/tools
OUT      ?= out
SEED     ?= 7
GROW_ONLY ?= block-0,block-1
# The lots grown per city (a garden and a verge; not every city has block-1).
grow_berlin   ?= block-0,block-1,block-0-street-0
grow_helsinki ?= block-2,block-5,block-2-street-0
grow_monaco   ?= block-0,block-2,block-0-street-0
grow_london   ?= block-0,block-1,block-0-street-0
GROUP_FLAGS ?=
SHARED   ?= $(or $(GF_SHARED_DATA),../../../shared/data)
MEASURE  ?= ../../scripts/measure
NODE_PATH ?= $(or $(GF_GLTF_VALIDATOR_DIR),../../build/node-tools/node_modules)
export GF_CONFIG_DIR ?= $(abspath ../../configs)
export NODE_PATH

# Forestry cities: name -> folder of OSM GeoJSON layers.
city_berlin := ../data/berlin-neukoelln
# Models: name -> mesh file.
model_ingolstadt-4018257 := ../data/ingolstadt-4018257/4018257.obj
ifneq ($(wildcard $(SHARED)/geo/.),)
city_helsinki := $(SHARED)/geo/osm-helsinki-center
city_monaco   := $(SHARED)/geo/osm-monaco
city_london   := $(SHARED)/geo/osm-london-stgeorges
parcels_cambridge := $(SHARED)/geo/cambridge-ma-parcels/parcels_cambridgeport.geojson
endif
ifneq ($(wildcard $(SHARED)/meshes/.),)
model_ingolstadt-4018115 := $(SHARED)/meshes/ingolstadt-lod3/4018115.obj
model_ingolstadt-4018128 := $(SHARED)/meshes/ingolstadt-lod3/4018128.obj
model_rotterdam          := $(SHARED)/meshes/cityjson-cjio/rotterdam_subset.obj
model_delft              := $(SHARED)/meshes/cityjson-cjio/delft.obj
endif

CITIES  ?= $(patsubst city_%,%,$(filter city_%,$(.VARIABLES)))
PARCELS ?= $(patsubst parcels_%,%,$(filter parcels_%,$(.VARIABLES)))
MODELS  ?= $(patsubst model_%,%,$(filter model_%,$(.VARIABLES)))

forest_files := plants.geojson fitted-plants.geojson stats.json preset-stats.json trees.validation.json
all: $(foreach c,$(CITIES),$(addprefix $(OUT)/$(c)/,$(forest_files))) \
     $(foreach p,$(PARCELS),$(OUT)/$(p)/plants.geojson) \
     $(foreach m,$(MODELS),$(OUT)/$(m)/lod.lod.json $(OUT)/$(m)/abstract.glb)

# The rules of one city; $(1) is its name, $(2) its folder.
define forest
$(OUT)/$(1)/plants.geojson $(OUT)/$(1)/lots.geojson &: $(2)/highways.geojson $(2)/areas.geojson $(2)/buildings.geojson
	mkdir -p $(OUT)/$(1)
	$(MEASURE) $(OUT)/$(1)/place.time.json $(BIN)/ppm-place --osm-highways $(2)/highways.geojson \
	  --osm-areas $(2)/areas.geojson --osm-buildings $(2)/buildings.geojson --seed $(SEED) -q \
	  -o $(OUT)/$(1)/plants.geojson --lots-output $(OUT)/$(1)/lots.geojson --preview $(OUT)/$(1)/plants.png
$(OUT)/$(1)/fitted.geojson: $(OUT)/$(1)/lots.geojson $(2)/trees.geojson
	$(MEASURE) $(OUT)/$(1)/fit.time.json $(BIN)/coverage-infer fit -i $(2)/trees.geojson --lots $$< -o $$@ -q
$(OUT)/$(1)/fitted-plants.geojson: $(OUT)/$(1)/fitted.geojson
	$(MEASURE) $(OUT)/$(1)/replace.time.json $(BIN)/ppm-place -i $$< -o $$@ --seed $(SEED) -q
$(OUT)/$(1)/stats.json: $(OUT)/$(1)/fitted-plants.geojson $(OUT)/$(1)/lots.geojson $(2)/trees.geojson
	$(MEASURE) $(OUT)/$(1)/stats.time.json $(BIN)/coverage-infer stats -i $(2)/trees.geojson \
	  --lots $(OUT)/$(1)/lots.geojson --compare $$< --compare-label fitted --uniform --by-zone \
	  --highways $(2)/highways.geojson -o $$@ -q
$(OUT)/$(1)/preset-stats.json: $(OUT)/$(1)/plants.geojson $(OUT)/$(1)/lots.geojson $(2)/trees.geojson
	$(MEASURE) $(OUT)/$(1)/preset-stats.time.json $(BIN)/coverage-infer stats -i $(2)/trees.geojson \
	  --lots $(OUT)/$(1)/lots.geojson --compare $$< --compare-label presets --by-zone \
	  --highways $(2)/highways.geojson -o $$@ -q
$(OUT)/$(1)/trees.glb: $(OUT)/$(1)/fitted-plants.geojson $(OUT)/$(1)/lots.geojson
	$(MEASURE) $(OUT)/$(1)/grow.time.json $(BIN)/grow-trees -i $$< --lots $(OUT)/$(1)/lots.geojson \
	  --only $(or $(grow_$(1)),$(GROW_ONLY)) -o $$@ --seed $(SEED) -q
$(OUT)/$(1)/trees.validation.json: $(OUT)/$(1)/trees.glb
	if command -v node >/dev/null 2>&1; then node validate-gltf.js $$@ $$<; \
	else echo '{"files": {}, "skipped": "Node.js not installed"}' > $$@; fi
endef
$(foreach c,$(CITIES),$(eval $(call forest,$(c),$(city_$(c)))))

define parcels
$(OUT)/$(1)/plants.geojson: $(2)
	mkdir -p $(OUT)/$(1)
	$(MEASURE) $(OUT)/$(1)/place.time.json $(BIN)/ppm-place -i $$< --id-property id --default-zone residential --skip-invalid --seed $(SEED) -q -o $$@ \
	  --lots-output $(OUT)/$(1)/lots.geojson
endef
$(foreach p,$(PARCELS),$(eval $(call parcels,$(p),$(parcels_$(p)))))

define shapes
$(OUT)/$(1)/groups.json: $(2)
	mkdir -p $(OUT)/$(1)
	$(MEASURE) $(OUT)/$(1)/group.time.json $(BIN)/gestalt-group -i $$< -o $$@ --preview $(OUT)/$(1)/groups.png -q $(GROUP_FLAGS)
$(OUT)/$(1)/abstract.glb: $(OUT)/$(1)/groups.json
	$(MEASURE) $(OUT)/$(1)/abstract.time.json $(BIN)/abstract -i $(2) -g $$< -o $$@ --report $(OUT)/$(1)/abstract.json -q
$(OUT)/$(1)/lod.lod.json: $(OUT)/$(1)/groups.json
	$(MEASURE) $(OUT)/$(1)/lod.time.json $(BIN)/lod-chain -i $(2) -g $$< -o $(OUT)/$(1)/lod --levels 3 \
	  --views 16 --samples 20000 -q
endef
$(foreach m,$(MODELS),$(eval $(call shapes,$(m),$(model_$(m)))))

clean:
	rm -rf $(OUT)

.DELETE_ON_ERROR:
.SECONDARY:
.PHONY: all clean
