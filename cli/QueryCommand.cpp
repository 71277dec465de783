#include "cli/QueryCommand.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "analysis/NumberText.hpp"
#include "analysis/WindowTolerance.hpp"
#include "cli/DatabaseArgument.hpp"
#include "cli/JsonObject.hpp"
#include "engine/ContactLaw.hpp"
#include "store/ResultQuery.hpp"
#include "store/ResultStore.hpp"

namespace jamsweep::cli {

namespace {

struct QueryOptions {
    std::vector<std::string> targets;
    std::string db, format = "table", campaign, law, sql;
    std::optional<double> nu_min, nu_max, gamma_min, gamma_max;
};

struct Cell {
    int type = SQLITE_NULL;
    double d = 0;
    long long i = 0;
    std::string s;
};

std::string csvQuote(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string text(const Cell& c, bool full_precision) {
    switch (c.type) {
    case SQLITE_NULL:
        return "";
    case SQLITE_INTEGER:
        return std::to_string(c.i);
    case SQLITE_FLOAT: {
        if (full_precision) return formatDouble(c.d);
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", c.d);
        return buf;
    }
    default:
        return c.s;
    }
}

// A blob as SQLite writes one, X'0AFF': its bytes may hold NULs and need not be text.
std::string blobLiteral(const std::string& bytes) {
    static const char* hex = "0123456789ABCDEF";
    std::string out = "X'";
    for (unsigned char c : bytes)
        out += hex[c >> 4], out += hex[c & 15];
    return out + "'";
}

// A statement's rows, read whole: query prints the rows of several databases as one table.
struct Table {
    std::vector<std::string> names;
    std::vector<std::vector<Cell>> rows;
};

// The rows of st; its last `hidden` columns are read but not shown (they join databases).
Table readTable(sql::Statement& st, int hidden = 0) {
    Table t;
    const int ncol = st.columnCount();
    for (int i = 0; i < ncol - hidden; ++i)
        t.names.push_back(st.columnName(i));
    while (st.step()) {
        std::vector<Cell> row(ncol);
        for (int i = 0; i < ncol; ++i) {
            row[i].type = st.columnType(i);
            if (row[i].type == SQLITE_FLOAT)
                row[i].d = st.getDouble(i);
            else if (row[i].type == SQLITE_INTEGER)
                row[i].i = st.getInt(i);
            else if (row[i].type == SQLITE_BLOB)
                row[i].s = blobLiteral(st.getBlob(i));
            else if (row[i].type != SQLITE_NULL)
                row[i].s = st.getText(i);
        }
        t.rows.push_back(std::move(row));
    }
    return t;
}

void print(const Table& table, const std::string& format) {
    const std::vector<std::string>& names = table.names;
    const std::vector<std::vector<Cell>>& rows = table.rows;
    const int ncol = static_cast<int>(names.size());
    // JSON keys must differ (a reader keeps one of two alike): the second "a" is "a_2".
    std::vector<std::string> keys = names;
    for (int i = 0; i < ncol; ++i)
        for (int k = 2; std::count(keys.begin(), keys.begin() + i, keys[i]) > 0; ++k)
            keys[i] = names[i] + "_" + std::to_string(k);
    if (format == "csv") {
        for (int i = 0; i < ncol; ++i)
            std::printf("%s%s", i ? "," : "", csvQuote(names[i]).c_str());
        std::printf("\n");
        for (const auto& row : rows) {
            for (int i = 0; i < ncol; ++i)
                std::printf("%s%s", i ? "," : "", csvQuote(text(row[i], true)).c_str());
            std::printf("\n");
        }
    } else if (format == "json") {
        std::printf("[");
        for (std::size_t r = 0; r < rows.size(); ++r) {
            JsonObject j;
            for (int i = 0; i < ncol; ++i) {
                const Cell& c = rows[r][i];
                if (c.type == SQLITE_FLOAT)
                    j.add(keys[i], c.d);
                else if (c.type == SQLITE_INTEGER)
                    j.addInteger(keys[i], c.i);
                else if (c.type == SQLITE_NULL)
                    j.addNull(keys[i]);
                else
                    j.add(keys[i], c.s);
            }
            std::printf("%s\n%s", r ? "," : "", j.str().c_str());
        }
        std::printf("%s]\n", rows.empty() ? "" : "\n");
    } else {
        std::vector<std::size_t> width(ncol);
        for (int i = 0; i < ncol; ++i)
            width[i] = names[i].size();
        for (const auto& row : rows)
            for (int i = 0; i < ncol; ++i)
                width[i] = std::max(width[i], text(row[i], false).size());
        for (int i = 0; i < ncol; ++i)
            std::printf("%s%-*s", i ? "  " : "", static_cast<int>(width[i]), names[i].c_str());
        std::printf("\n");
        for (const auto& row : rows) {
            for (int i = 0; i < ncol; ++i)
                std::printf("%s%-*s", i ? "  " : "", static_cast<int>(width[i]),
                            text(row[i], false).c_str());
            std::printf("\n");
        }
    }
}

} // namespace

void addQueryCommand(CLI::App& app) {
    auto opt = std::make_shared<QueryOptions>();
    CLI::App* cmd = app.add_subcommand("query", "Results as a table, CSV or JSON (read-only)");
    cmd->add_option("targets", opt->targets,
                    "Campaign files (.toml) or databases; the rows of several are one table (a "
                    "task in two copies of a database once)");
    cmd->add_option("--db", opt->db,
                    "Results database (with a campaign file: that campaign's rows "
                    "of it)");
    cmd->add_option("--format", opt->format, "table, csv or json")
        ->check(CLI::IsMember({"table", "csv", "json"}))
        ->capture_default_str();
    cmd->add_option("--campaign", opt->campaign, "Only this campaign");
    cmd->add_option("--law", opt->law, "Only this contact law");
    cmd->add_option("--nu-min", opt->nu_min, "Smallest nu");
    cmd->add_option("--nu-max", opt->nu_max, "Largest nu");
    cmd->add_option("--gamma-min", opt->gamma_min, "Smallest Gamma");
    cmd->add_option("--gamma-max", opt->gamma_max, "Largest Gamma");
    cmd->add_option("--sql", opt->sql,
                    "A read-only SQL statement instead of the filters (one database)");
    cmd->callback([opt, cmd]() {
        std::string campaign = opt->campaign;
        const bool has_sql = cmd->count("--sql") > 0;
        std::vector<std::filesystem::path> databases;
        if (!opt->db.empty()) {
            if (opt->targets.size() > 1)
                throwInvalid("db: with --db give one campaign file (its campaign's rows of the "
                             "database are read), not " +
                             std::to_string(opt->targets.size()) + " targets");
            if (!opt->targets.empty()) {
                const std::string& target = opt->targets.front();
                if (!isCampaignFile(target))
                    throwInvalid("db: give the database as the target or with --db, not both (" +
                                 target + " and " + opt->db + ")");
                // A campaign file with --db: that campaign's results in that database.
                const std::string name = loadCampaign(target).name;
                if (!campaign.empty() && campaign != name)
                    throwInvalid("campaign: " + campaign + " is not the campaign of " + target +
                                 " (" + name + ")");
                if (has_sql)
                    throwInvalid("sql: the statement replaces the campaign selection of " + target +
                                 "; give the database alone");
                campaign = name;
            }
            databases.emplace_back(opt->db);
        } else {
            for (const std::string& target : opt->targets)
                databases.push_back(resolveDatabase(target, ""));
            if (databases.empty()) throwInvalid("give a campaign file or a database (or --db)");
        }
        if (has_sql && databases.size() > 1)
            throwInvalid("sql: a statement reads one database; give one, not " +
                         std::to_string(databases.size()) + " (the filters read several)");
        for (const auto& [option, bound] :
             {std::pair{"nu-min", opt->nu_min}, std::pair{"nu-max", opt->nu_max},
              std::pair{"gamma-min", opt->gamma_min}, std::pair{"gamma-max", opt->gamma_max}})
            if (bound && !(std::isfinite(*bound) && *bound > 0.0))
                throwInvalid(std::string(option) + ": must be a positive number, got " +
                             analysis::numberText(*bound, "%g"));
        for (const auto& [option, bound] :
             {std::pair{"nu-min", opt->nu_min}, std::pair{"nu-max", opt->nu_max}})
            if (bound && *bound > 1.0)
                throwInvalid(std::string(option) + ": must be a volume fraction in (0, 1], got " +
                             analysis::numberText(*bound, "%g"));
        // An empty range is a mistake, not a question whose answer is no rows.
        for (const auto& [name, lo, hi] : {std::tuple{"nu", opt->nu_min, opt->nu_max},
                                           std::tuple{"gamma", opt->gamma_min, opt->gamma_max}})
            if (lo && hi && *lo > *hi)
                throwInvalid(std::string(name) + "-min " + analysis::numberText(*lo, "%g") +
                             " is above " + name + "-max " + analysis::numberText(*hi, "%g") +
                             ": the range is empty");
        if (has_sql) {
            for (const char* filter :
                 {"--campaign", "--law", "--nu-min", "--nu-max", "--gamma-min", "--gamma-max"})
                if (cmd->count(filter) > 0)
                    throwInvalid(std::string("sql: the statement replaces the filters; put ") +
                                 filter + " into it as a WHERE clause instead");
        }
        if (!opt->law.empty()) parseLaw(opt->law); // names the laws there are
        if (has_sql) {
            ResultStore store = ResultStore::openForReading(databases.front());
            // SQL that does not prepare (a typo, an unknown column) is the user's: exit 2.
            std::optional<sql::Statement> prepared;
            try {
                prepared.emplace(store.database().prepare(opt->sql));
            } catch (const Error& e) {
                if (e.code() != ErrorCode::Storage || (e.detail() & 0xff) != SQLITE_ERROR) throw;
                throwInvalid("sql: " + store.database().errorMessage());
            }
            sql::Statement& st = *prepared;
            // Refused before it runs: query_only stops writes to this database, but not
            // VACUUM INTO's new file, which SQLite creates before it fails.
            if (!st.readOnly())
                throwInvalid("sql: not a read-only statement; query only reads the database");
            print(readTable(st), opt->format);
            return;
        }
        // Every database is opened (and its campaigns read) before anything is printed: a
        // missing or damaged one is an error, not a table that lacks its rows.
        std::vector<ResultStore> stores;
        for (const auto& path : databases)
            stores.push_back(ResultStore::openForReading(path));
        if (!campaign.empty()) {
            std::vector<std::string> names;
            for (ResultStore& store : stores)
                for (const StoredCampaign& c : store.campaigns())
                    if (std::find(names.begin(), names.end(), c.name) == names.end())
                        names.push_back(c.name);
            if (std::find(names.begin(), names.end(), campaign) == names.end()) {
                std::string held;
                for (const std::string& n : names)
                    held += (held.empty() ? "" : ", ") + n;
                const bool one = stores.size() == 1;
                throwInvalid("campaign: no campaign " + campaign + " in " +
                             (one ? stores.front().path().string()
                                  : "the " + std::to_string(stores.size()) + " databases") +
                             (held.empty() ? (one ? " (it holds none)" : " (they hold none)")
                                           : (one ? " (it holds " : " (they hold ") + held + ")"));
            }
        }
        // The bounds hold within fit's window tolerance: a value printed to 6 digits (10^-4.5 is
        // 3.16228e-05) selects the grid value it stands for.
        const double lo = 1.0 - analysis::kWindowTolerance, hi = 1.0 + analysis::kWindowTolerance;
        auto scaled = [](std::optional<double> v, double f) {
            return v ? std::optional<double>(*v * f) : std::nullopt;
        };
        const ResultFilter filter{campaign,
                                  opt->law,
                                  scaled(opt->nu_min, lo),
                                  scaled(opt->nu_max, hi),
                                  scaled(opt->gamma_min, lo),
                                  scaled(opt->gamma_max, hi)};
        Table table;
        // (campaign, task hash): the same task in two copies of a database. A copy can lag
        // (a snapshot taken before fill-correlations filled sigma_pi_corr): the row with more
        // values is kept, whichever database came first.
        std::map<std::pair<std::string, std::string>, std::size_t> row_of;
        auto known = [](const std::vector<Cell>& row) {
            return std::count_if(row.begin(), row.end(),
                                 [](const Cell& c) { return c.type != SQLITE_NULL; });
        };
        for (ResultStore& store : stores) {
            auto st = selectResults(store, filter); // task_hash last, read but not shown
            Table part = readTable(st, 1);
            table.names = part.names;
            for (auto& row : part.rows) {
                const auto [it, added] =
                    row_of.emplace(std::pair{row[0].s, row.back().s}, table.rows.size());
                row.pop_back();
                if (added)
                    table.rows.push_back(std::move(row));
                else if (known(row) > known(table.rows[it->second]))
                    table.rows[it->second] = std::move(row);
            }
        }
        // Campaign, law, nu, Gamma, seed, as one database's rows are ordered.
        std::stable_sort(table.rows.begin(), table.rows.end(), [](const auto& a, const auto& b) {
            return std::tie(a[0].s, a[1].s, a[5].d, a[6].d, a[7].i) <
                   std::tie(b[0].s, b[1].s, b[5].d, b[6].d, b[7].i);
        });
        print(table, opt->format);
    });
}

} // namespace jamsweep::cli
